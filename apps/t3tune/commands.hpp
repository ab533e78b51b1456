// One function per subcommand; each lives in its own cmd_<name>.cpp and registers itself on the app.
// A command's callback throws t3tune::InputError for bad input; main() turns that into one line and exit 2.
#pragma once

#include <CLI/CLI.hpp>

namespace t3tune::app {

void AddEvalCommand(CLI::App& app);
void AddRunCommand(CLI::App& app);
void AddCompareCommand(CLI::App& app);
void AddPlotCommand(CLI::App& app);
void AddGenerateCommand(CLI::App& app);
void AddIdentifyCommand(CLI::App& app);
void AddSimulateCommand(CLI::App& app);
void AddReplayCommand(CLI::App& app);
void AddTuneCommand(CLI::App& app);
void AddValidateCommand(CLI::App& app);
void AddExportCommand(CLI::App& app);

}  // namespace t3tune::app
