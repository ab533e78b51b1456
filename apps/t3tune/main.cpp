// t3tune: identify a type-3 fuzzy model of a robot's dynamics, tune its controller, export it.
#include <cstdio>
#include <cstdlib>
#include <exception>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "sigint_flag.hpp"
#include "t3tune/core/cancel.hpp"
#include "t3tune/core/input_error.hpp"
#include "t3tune/core/quote.hpp"
#include "t3tune/fuzzy/evaluator_backend.hpp"

namespace {

// Under mpirun every rank reads the same input and fails on it with the same message: rank 0 alone prints it.
bool IsOtherMpiRank() {
  for (const char* name : {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK"}) {
    const char* v = std::getenv(name);
    if (v != nullptr && std::atoi(v) > 0) return true;
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"t3tune: type-3 fuzzy identification, controller tuning and export for chained-form robots"};
  app.require_subcommand(1);
  app.set_version_flag("--version", T3TUNE_VERSION);
  t3tune::app::AddEvalCommand(app);
  t3tune::app::AddRunCommand(app);
  t3tune::app::AddCompareCommand(app);
  t3tune::app::AddPlotCommand(app);
  t3tune::app::AddGenerateCommand(app);
  t3tune::app::AddIdentifyCommand(app);
  t3tune::app::AddSimulateCommand(app);
  t3tune::app::AddReplayCommand(app);
  t3tune::app::AddTuneCommand(app);
  t3tune::app::AddValidateCommand(app);
  t3tune::app::AddExportCommand(app);
  try {
    t3tune::ActiveEvaluatorBackend();  // a bad T3TUNE_EVALUATOR_BACKEND is refused before any work
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // One line (CLI11's own exit() adds a second "Run with --help" line); CLI11 echoes the user's text.
    std::fprintf(stderr, "t3tune: error: %s (see --help)\n", t3tune::EscapeForMessage(e.what()).c_str());
    return 2;
  } catch (const t3tune::InputError& e) {
    if (!IsOtherMpiRank()) std::fprintf(stderr, "t3tune: error: %s\n", t3tune::EscapeForMessage(e.what(), 400).c_str());
    return 2;
  } catch (const t3tune::Cancelled& e) {
    std::fprintf(stderr, "t3tune: %s by Ctrl-C (SIGINT); nothing written\n", e.what());
    return t3tune::app::kExitInterrupted;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "t3tune: internal error: %s\n", e.what());
    return 1;
  }
  return 0;
}
