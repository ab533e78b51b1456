// One function per subcommand; each lives in its own cmd_<name>.cpp and registers itself on the app.
// A command's callback throws t3tune::InputError for bad input; main() turns that into one line and exit 2.
#pragma once

#include <CLI/CLI.hpp>

namespace t3tune::app {

void AddEvalCommand(CLI::App& app);
void AddRunCommand(CLI::App& app);

}  // namespace t3tune::app
