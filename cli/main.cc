// vilivo: the one command-line program of the harness, with git-style subcommands.
#include <iostream>

#include "cli/commands.h"
#include "vilivo/core/error.h"
#include "vilivo/core/simd.h"

int main(int argc, char** argv) {
  CLI::App app{"ViLiVO: virtual LiDAR-visual odometry for a surround-view fisheye rig, and the "
               "simulator that tests it"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "vilivo 0.1.0");
  std::string simd_target;
  app.add_option("--simd-target", simd_target,
                 "Run the SIMD kernels on one target (avx3, avx2, sse4, neon, scalar; best by default, or "
                 "VILIVO_SIMD_TARGET): the same bytes on every one, for timing and checking")
      ->envname("VILIVO_SIMD_TARGET");
  vilivo::cli::Action action;
  vilivo::cli::addCalibCommands(app, &action);
  vilivo::cli::addRunCommands(app, &action);
  vilivo::cli::addEvalCommands(app, &action);
  vilivo::cli::addFrontendCommands(app, &action);
  vilivo::cli::addSimCommands(app, &action);
  vilivo::cli::addExperimentCommands(app, &action);
  vilivo::cli::addSegmenterCommands(app, &action);
  // A first word that is neither a subcommand nor an option: name it (CLI11 would only say that a
  // subcommand is required).
  if (argc > 1 && argv[1][0] != '-') {
    bool known = false;
    for (const CLI::App* sub : app.get_subcommands({})) known |= sub->check_name(argv[1]);
    if (!known) {
      std::cerr << "error: '" << argv[1] << "' is not a vilivo command (vilivo --help lists them)\n";
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (!simd_target.empty()) vilivo::selectSimdTarget(simd_target, "command line", "--simd-target (or VILIVO_SIMD_TARGET)");
    return action ? action() : 0;
  } catch (const vilivo::InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << "\n";
    return 3;
  }
}
