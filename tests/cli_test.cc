// The `vilivo` program as a user runs it: exit codes and the messages on bad input.
#include <gtest/gtest.h>

#include "tests/cli_run.h"
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace {

using cli_testing::CliRun;

CliRun vilivo(const std::string& args) {
  const CliRun r = cli_testing::runCli(args);
  // A crash (a signal) is never an acceptable answer to bad input.
  EXPECT_GE(r.exit_code, 0) << args << " died: " << r.output;
  return r;
}

TEST(CliTest, HelpListsTheSubcommands) {
  const CliRun r = vilivo("--help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("calib"), std::string::npos);
  EXPECT_EQ(vilivo("calib --help").exit_code, 0);
  EXPECT_NE(vilivo("no-such-command").exit_code, 0);
}

TEST(CliTest, CalibShowPrintsEveryCamera) {
  const CliRun r = vilivo("calib show scenes/rigs/default.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* name : {"front", "rear", "left", "right", "radial_poly", "1280x800"})
    EXPECT_NE(r.output.find(name), std::string::npos) << name;
}

TEST(CliTest, CalibCheckAcceptsTheDefaultRigs) {
  EXPECT_EQ(vilivo("calib check scenes/rigs/default.yaml").exit_code, 0);
  EXPECT_EQ(vilivo("calib check scenes/rigs/default-640x400.yaml").exit_code, 0);
}

TEST(CliTest, CalibCheckRejectsBadFilesWithTheFieldNamed) {
  struct Case {
    const char* file;
    const char* message;
  };
  for (const Case& c : {Case{"bad_quaternion.yaml", "cameras[front].T_B_C.quaternion_xyzw: expected a unit quaternion"},
                        Case{"bad_nan.yaml", "cameras[front].intrinsics.k2: expected a finite number"},
                        Case{"bad_not_monotonic.yaml", "monotonic"},
                        Case{"bad_unknown_model.yaml", "cameras[front].model"},
                        Case{"bad_missing_wheelbase.yaml", "vehicle.wheelbase"},
                        Case{"bad_yaml.yaml", "valid YAML"}}) {
    const CliRun r = vilivo(std::string("calib check tests/data/calib/") + c.file);
    EXPECT_EQ(r.exit_code, 2) << c.file << ": " << r.output;
    EXPECT_NE(r.output.find(std::string("tests/data/calib/") + c.file + ":"), std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << r.output;
  }
  const CliRun missing = vilivo("calib check no/such/rig.yaml");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.output.find("no/such/rig.yaml"), std::string::npos);
}

TEST(CliTest, CalibCheckFailsARigThatCannotMakeASurroundView) {
  const CliRun r = vilivo("calib check tests/data/calib/sky_left_camera.yaml");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("'left' sees none of the ground"), std::string::npos) << r.output;
}

TEST(CliTest, CalibImportWoodScape) {
  const std::string out = ::testing::TempDir() + "/vilivo_ws_rig_" + std::to_string(::getpid()) + ".yaml";
  const CliRun r = vilivo("calib import --woodscape tests/data/calib/woodscape_fv.json --vehicle-from "
                       "scenes/rigs/default.yaml -o " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const CliRun show = vilivo("calib show " + out);
  EXPECT_EQ(show.exit_code, 0);
  EXPECT_NE(show.output.find("1280x966"), std::string::npos) << show.output;
  std::remove(out.c_str());
}

}  // namespace

namespace experiment {

std::string tempDir(const std::string& name) {
  return ::testing::TempDir() + "/vilivo_cli_" + name + "_" + std::to_string(::getpid());
}

bool exists(const std::string& path) { return std::ifstream(path).good(); }

TEST(CliTest, ExperimentWritesTheResultsTreeForEveryMode) {
  const std::string out = tempDir("experiment");
  const CliRun r = vilivo("experiment tests/data/e2e/garage-10s.yaml --resolution 320x200 --frames 0:30 -o " + out +
                          " --run r1 --commit abc123");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* mode : {"scan-only", "feature-only", "scan+feature", "odometry"}) {
    const std::string dir = out + "/e2e-garage/" + mode + "/r1/";
    for (const char* f : {"run.json", "metrics.json", "trajectory.tum", "groundtruth.tum", "diagnostics.csv"})
      EXPECT_TRUE(exists(dir + f)) << dir << f;
    EXPECT_NE(r.output.find(mode), std::string::npos) << r.output;
  }
  EXPECT_TRUE(exists(out + "/e2e-garage/scan+feature/r1/inspect/scenario-preview.png"));
  std::ifstream run_json(out + "/e2e-garage/scan+feature/r1/run.json");
  const std::string text((std::istreambuf_iterator<char>(run_json)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"commit\": \"abc123\""), std::string::npos) << text;
  EXPECT_NE(text.find("\"frames\": 30"), std::string::npos) << text;
  // The dashboard reads the tree as it is.
  const CliRun d = vilivo("dashboard " + out + " --no-plots -o " + out + "/dashboard.html");
  EXPECT_EQ(d.exit_code, 0) << d.output;
  EXPECT_NE(d.output.find("4 rows"), std::string::npos) << d.output;
  std::filesystem::remove_all(out);
}

TEST(CliTest, ExperimentRejectsBadInputWithTheFieldNamed) {
  const std::string out = tempDir("experiment_bad");
  CliRun r = vilivo("experiment tests/data/e2e/garage-10s.yaml --modes scan,teleport -o " + out);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("teleport"), std::string::npos) << r.output;
  r = vilivo("experiment tests/data/e2e/garage-10s.yaml --modes scan,scan -o " + out);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("each mode once"), std::string::npos) << r.output;
  r = vilivo("experiment tests/data/e2e/garage-10s.yaml --resolution 300x300 -o " + out);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--resolution"), std::string::npos) << r.output;
  for (const char* res : {"64000x40000", "4000000000x2500000000", "-320x200"}) {
    r = vilivo("experiment tests/data/e2e/garage-10s.yaml --resolution " + std::string(res) + " -o " + out);
    EXPECT_EQ(r.exit_code, 2) << res << ": " << r.output;
    EXPECT_NE(r.output.find("--resolution"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("internal error"), std::string::npos) << r.output;
  }
  r = vilivo("experiment tests/data/e2e/no-such.yaml -o " + out);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("no-such.yaml"), std::string::npos) << r.output;
  r = vilivo("experiment tests/data/e2e/garage-10s.yaml --run a/b -o " + out);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--run"), std::string::npos) << r.output;
  std::filesystem::remove_all(out);
}

// `vilivo segmenter errors` and `fit` on a few rendered frames: the table and the JSON, the fitted
// block; bad input names what was wrong.
TEST(CliTest, SegmenterErrorsAndFit) {
  const std::string out = tempDir("segmenter_errors");
  CliRun r = vilivo("segmenter errors tests/data/e2e/lot-10s.yaml --frames 0:4 --resolution 320x200 -o " + out +
                    "/errors.json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("| boundary displacement spread"), std::string::npos) << r.output;
  std::ifstream json(out + "/errors.json");
  const std::string text((std::istreambuf_iterator<char>(json)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"frames\": 4"), std::string::npos) << text;
  r = vilivo("segmenter fit tests/data/e2e/lot-10s.yaml --frames 0:4 --resolution 320x200 --rounds 1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("segmentation_noise:\n  boundary_displacement_px:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("| network | fitted model | harsh preset |"), std::string::npos) << r.output;
  r = vilivo("segmenter fit tests/data/e2e/lot-10s.yaml --start gentle");
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("--start"), std::string::npos) << r.output;
  r = vilivo("segmenter errors " + out);  // a folder that is not a dataset
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(out), std::string::npos) << r.output;
  r = vilivo("experiment tests/data/e2e/lot-10s.yaml --noise-preset gentle -o " + out);
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("--noise-preset"), std::string::npos) << r.output;
  std::filesystem::remove_all(out);
}

// No silent success: a run whose camera images are mostly missing exits 1 (with the outputs
// written) unless --allow-missing; CAN that does not cover the frames, or a wheel speed beyond
// physical limits, is an input error naming odometry.csv.
TEST(CliTest, RunRefusesToSucceedOnMissingImagesOrBadCan) {
  namespace fs = std::filesystem;
  const std::string root = tempDir("run_silent");
  const std::string ds = root + "/ds";
  ASSERT_EQ(vilivo("sim tests/data/e2e/garage-10s.yaml --resolution 320x200 -o " + ds).exit_code, 0);
  const auto copy = [&](const std::string& name) {
    fs::copy(ds, root + "/" + name, fs::copy_options::recursive);
    return root + "/" + name;
  };
  const std::string missing = copy("missing");
  for (const auto& e : fs::directory_iterator(missing + "/cameras/front/rgb")) fs::remove(e.path());
  // The dataset verifies against its manifest; the damaged copy does not, naming the first file.
  CliRun r = vilivo("dataset verify " + ds);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("match manifest.json"), std::string::npos) << r.output;
  r = vilivo("dataset verify " + missing);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("cameras/front/rgb/000000.png"), std::string::npos) << r.output;
  r = vilivo("run " + missing + " --mode feature --frames 0:20 -o " + root + "/o1");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("20 of 80 camera images were missing"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(root + "/o1/diagnostics.csv"));
  r = vilivo("run " + missing + " --mode feature --frames 0:20 --allow-missing -o " + root + "/o2");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("warning"), std::string::npos) << r.output;

  const auto readText = [](const std::string& p) {
    std::ifstream in(p);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  const std::string can = readText(ds + "/odometry.csv");
  const std::string short_can = copy("short_can");
  std::ofstream(short_can + "/odometry.csv") << can.substr(0, can.find('\n', can.size() / 4) + 1);
  // An edited file fails the manifest's hash first; with --no-verify the CAN checks of a user's
  // own recording speak.
  r = vilivo("run " + short_can + " --mode feature -o " + root + "/o3");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("odometry.csv: sha256"), std::string::npos) << r.output;
  r = vilivo("run " + short_can + " --mode feature --no-verify -o " + root + "/o3");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("odometry.csv"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("covering every frame"), std::string::npos) << r.output;

  const std::string huge = copy("huge_speed");
  std::string text = can;
  const size_t line3 = text.find('\n', text.find('\n', text.find('\n') + 1) + 1) + 1;  // the 4th line
  const size_t c1 = text.find(',', line3), c2 = text.find(',', c1 + 1);
  text.replace(c1 + 1, c2 - c1 - 1, "1e300");
  std::ofstream(huge + "/odometry.csv") << text;
  r = vilivo("run " + huge + " --mode feature --frames 0:20 --no-verify -o " + root + "/o4");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("odometry.csv:4"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("wheel_speed"), std::string::npos) << r.output;
  // An output folder that cannot be made fails before the work (a read-only folder likewise, for a
  // user who is not root).
  for (const std::string& cmd : {"run " + ds + " --mode feature", "experiment " + ds, "export euroc " + ds + " --camera front"}) {
    r = vilivo(cmd + " -o " + ds + "/frames.csv/out");
    EXPECT_EQ(r.exit_code, 2) << cmd << ": " << r.output;
    EXPECT_NE(r.output.find("-o"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("frames/s"), std::string::npos) << r.output;
  }
  fs::remove_all(root);
}

TEST(CliTest, ScenePreviewWritesAPictureAndRejectsAPathOffTheScene) {
  const std::string out = tempDir("preview");
  std::filesystem::create_directories(out);
  CliRun r = vilivo("scene preview scenes/scenarios/demo-garage.yaml -o " + out + "/p.png");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(exists(out + "/p.png"));
  // The demo's scenario with a waypoint 120 m north, outside the garage.
  std::ifstream in("scenes/scenarios/demo-garage.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t at = text.find("  points:");
  ASSERT_NE(at, std::string::npos);
  text = text.substr(0, at) + "  points: [[13, 0], [24.5, 0], [24.5, 120]]\n";
  const std::string cwd = std::filesystem::current_path().string();
  for (const char* key : {"scene: ../", "rig: ../"}) {
    const size_t k = text.find(key);
    ASSERT_NE(k, std::string::npos);
    text.replace(k + std::string(key).size() - 3, 3, cwd + "/scenes/");
  }
  std::ofstream(out + "/far.yaml") << text;
  r = vilivo("scene preview " + out + "/far.yaml -o " + out + "/far.png");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("far.yaml"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("leaves"), std::string::npos) << r.output;
  EXPECT_FALSE(exists(out + "/far.png"));
  std::filesystem::remove_all(out);
}

// The two backends from the command line: the cross-check's table and exit code, a dataset
// rendered with osmesa (its renderer recorded, and refused when resumed with the other backend),
// and an unknown backend named in the error.
TEST(CliTest, RendererBackendsFromTheCommandLine) {
  const std::string out = tempDir("renderers");
  CliRun r = vilivo("scene crosscheck tests/data/e2e/garage-10s.yaml --frames 0:1 --resolution 320x200");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("osmesa ms"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("agree"), std::string::npos) << r.output;
  // An impossible bound fails the check.
  r = vilivo("scene crosscheck tests/data/e2e/garage-10s.yaml --frames 0:1 --resolution 320x200 --min-psnr 99");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("DISAGREE"), std::string::npos) << r.output;

  r = vilivo("sim tests/data/e2e/garage-10s.yaml --renderer osmesa --frames 0:2 --resolution 320x200 -o " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream txt(out + "/renderer.txt");
  std::string backend;
  txt >> backend;
  EXPECT_EQ(backend, "osmesa");
  EXPECT_TRUE(exists(out + "/cameras/front/rgb/000001.png"));
  r = vilivo("sim tests/data/e2e/garage-10s.yaml --renderer embree --frames 0:3 --resolution 320x200 -o " + out);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("renderer.txt"), std::string::npos) << r.output;

  r = vilivo("sim tests/data/e2e/garage-10s.yaml --renderer vulkan -o " + out + "/x");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("embree or osmesa"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("vulkan"), std::string::npos) << r.output;
  std::filesystem::remove_all(out);
}

}  // namespace experiment
