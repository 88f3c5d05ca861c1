// The subcommands of the `vilivo` program. Each adds itself to the app and is a thin layer over
// a library: parsing arguments, calling the library, printing, choosing the exit code.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace vilivo::cli {

// The action of the chosen subcommand; returns the process exit code.
using Action = std::function<int()>;

void addCalibCommands(CLI::App& app, Action* action);
void addRunCommands(CLI::App& app, Action* action);
void addEvalCommands(CLI::App& app, Action* action);
void addFrontendCommands(CLI::App& app, Action* action);
void addSimCommands(CLI::App& app, Action* action);
void addExperimentCommands(CLI::App& app, Action* action);
void addSegmenterCommands(CLI::App& app, Action* action);

}  // namespace vilivo::cli
