// t3tune tune [--config C] [--spec S] --out DIR [--threads N] [--seed S] [--max-evaluations N] [--algorithm A]
//             [--resume]
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include "commands.hpp"
#include "cli_checks.hpp"
#include "t3tune/core/output_location.hpp"
#include "t3tune/core/input_error.hpp"
#include "t3tune/tune/rollout_problem.hpp"
#include "t3tune/tune/tune_outputs.hpp"
#include "t3tune/tune/tuner.hpp"
#include "t3tune/tune/tuning_spec.hpp"

namespace t3tune::app {
namespace {

constexpr int kExitInterrupted = 130;  // the shell's convention for "ended by SIGINT"

struct TuneCliOptions {
  std::string config_path, spec_path, out_dir, algorithm;
  int threads = 0, max_evaluations = 0, starts = 0;
  long long seed = -1;
  double max_time = -1.0, checkpoint_interval = -1.0;
  bool resume = false, quiet = false;
};

// Lock-free, so setting it from the signal handler is safe.
std::atomic<bool> g_stop{false};

extern "C" void OnSigint(int) {
  g_stop.store(true);
  std::signal(SIGINT, SIG_DFL);  // a second Ctrl-C ends the program at once
}

std::string DefaultSpecPath() {
  const std::string local = "tuning/paper.yaml";
  if (std::filesystem::exists(local)) return local;
  return std::string(T3TUNE_SOURCE_DIR) + "/" + local;
}

void RunTune(const TuneCliOptions& o) {
  CheckOutputDirectory(o.out_dir, "--out");
  const std::string spec_path = o.spec_path.empty() ? DefaultSpecPath() : o.spec_path;
  const TuningSpec spec = ReadTuningSpec(spec_path, o.config_path);
  TuneOptions options = spec.options;
  if (!o.algorithm.empty() && !StringToTuneAlgorithm(o.algorithm, &options.algorithm)) {
    throw InputError("--algorithm: unknown algorithm '" + o.algorithm + "' (expected one of " +
                     TuneAlgorithmNames() + ")");
  }
  options.num_threads = o.threads > 0 ? o.threads : ResolveThreadCount("0");
  if (o.seed >= 0) options.seed = static_cast<std::uint64_t>(o.seed);
  if (o.max_evaluations > 0) options.max_evaluations = o.max_evaluations;
  if (o.starts > 0) options.num_starts = o.starts;
  if (o.max_time >= 0.0) options.max_wall_seconds = o.max_time;
  if (o.checkpoint_interval >= 0.0) options.checkpoint_interval_seconds = o.checkpoint_interval;
  options.checkpoint_path = o.out_dir + "/checkpoint.json";
  options.resume = o.resume;
  options.show_progress = !o.quiet;
  options.stop_flag = &g_stop;
  std::string why;
  if (!options.IsValid(&why)) throw InputError(spec_path + " (with the command-line overrides): " + why);

  RolloutProblem problem(spec);
  TuneSummary summary;
  g_stop = false;
  auto* previous = std::signal(SIGINT, OnSigint);
  try {
    Tune(options, &problem, &summary);
  } catch (...) {
    std::signal(SIGINT, previous);
    throw;
  }
  std::signal(SIGINT, previous);

  if (summary.history.empty()) {
    std::fprintf(stderr, "t3tune tune: interrupted before the first evaluation finished; nothing written\n");
    std::exit(kExitInterrupted);
  }
  WriteTuneOutputs(o.out_dir, spec, summary);
  std::printf("t3tune tune: %s", summary.FullReport().c_str());
  std::printf("  wrote %s/tuned.json, %s/history.csv, %s/summary.json\n", o.out_dir.c_str(), o.out_dir.c_str(),
              o.out_dir.c_str());
  if (summary.termination == TuneTermination::kInterrupted) {
    std::fflush(stdout);
    std::fprintf(stderr, "t3tune tune: interrupted; the best so far is written. Continue with --resume.\n");
    std::exit(kExitInterrupted);
  }
  if (summary.termination == TuneTermination::kFailure) {
    std::fprintf(stderr, "t3tune tune: warning: %s\n", summary.message.c_str());
  }
}

}  // namespace

void AddTuneCommand(CLI::App& app) {
  auto opts = std::make_shared<TuneCliOptions>();
  CLI::App* cmd = app.add_subcommand("tune", "Tune controller gains with NLopt over a scenario ensemble");
  cmd->footer(
      "Examples:\n"
      "  t3tune tune --out runs/tune                          # tuning/paper.yaml, all cores\n"
      "  t3tune tune --spec tuning/robust.yaml --out runs/robust --threads 2 --seed 3\n"
      "  t3tune tune --out runs/tune --resume                 # continue after Ctrl-C\n"
      "  t3tune simulate --params runs/tune/tuned.json --out runs/tuned   # re-simulate the result\n"
      "Writes DIR/tuned.json, DIR/history.csv, DIR/summary.json and DIR/checkpoint.json. The result does not depend\n"
      "on --threads. Ctrl-C stops cleanly (exit status 130) keeping the best so far; --resume then ends exactly\n"
      "where the uninterrupted run would. Algorithms: " + TuneAlgorithmNames() + ".");
  cmd->add_option("--config", opts->config_path, "Base simulation config (YAML); overrides the spec's config:");
  cmd->add_option("--spec", opts->spec_path, "Tuning spec (YAML; default tuning/paper.yaml)");
  cmd->add_option("--out", opts->out_dir, "Output directory")->required();
  AddThreadsOption(cmd, &opts->threads, "Threads for the rollouts (default: all cores)");
  cmd->add_option("--seed", opts->seed, "Seed of the start design and the stochastic algorithms")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--max-evaluations", opts->max_evaluations, "Evaluation budget (overrides the spec)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--max-time", opts->max_time, "Wall-time budget in seconds, 0 = none (overrides the spec)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--algorithm", opts->algorithm, "NLopt algorithm (overrides the spec)");
  cmd->add_option("--starts", opts->starts, "Number of starts (overrides the spec)")->check(CLI::PositiveNumber);
  cmd->add_option("--checkpoint-interval", opts->checkpoint_interval, "Seconds between checkpoints, 0 = every evaluation")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--resume", opts->resume, "Continue from DIR/checkpoint.json");
  cmd->add_flag("--quiet", opts->quiet, "No progress line on stderr");
  cmd->callback([opts] { RunTune(*opts); });
}

}  // namespace t3tune::app
