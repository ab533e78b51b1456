// t3tune tune [--config C] [--spec S] --out DIR [--threads N] [--seed S] [--max-evaluations N] [--algorithm A]
//             [--resume]
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include "commands.hpp"
#include "cli_checks.hpp"
#include "sigint_flag.hpp"
#include "t3tune/core/atomic_file.hpp"
#include "t3tune/core/output_location.hpp"
#include "t3tune/core/input_error.hpp"
#include "t3tune/tune/rollout_problem.hpp"
#include "t3tune/tune/scenario_executor.hpp"
#include "t3tune/tune/tune_outputs.hpp"
#include "t3tune/tune/tuner.hpp"
#include "t3tune/tune/tuning_spec.hpp"
#include "t3tune/tune/tune_limits.hpp"
#include "workflows/tune_job.hpp"

namespace t3tune::app {
namespace {

struct TuneCliOptions {
  std::string config_path, spec_path;
  TuneOverrides overrides;
  bool quiet = false;
};

// The checkpoint is written into DIR.partial while the run lasts and lands in DIR with the results. --resume
// continues from the newest one: a killed run's (DIR.partial), else the last finished or interrupted run's
// (DIR, copied into DIR.partial first); with neither (killed before its first checkpoint) the run starts over.
void SelectResumePoint(const OutputDirectory& out, TuneOptions* options) {
  namespace fs = std::filesystem;
  const std::string staged = out.path() + "/checkpoint.jsonl", finished = out.final_path() + "/checkpoint.jsonl";
  options->checkpoint_path = staged;
  options->history_path = out.path() + "/history.csv";
  if (!options->resume || fs::exists(staged)) return;
  if (fs::exists(finished)) {
    WriteFileAtomic(staged, ReadFileToString(finished));
    return;
  }
  std::fprintf(stderr, "t3tune tune: --resume: no checkpoint in %s: starting the run from the beginning\n",
               out.final_path().c_str());
  options->resume = false;
}

void RunTune(const TuneCliOptions& o) {
  CheckOutputDirectory(o.overrides.out_dir, "--out");
  const std::string spec_path = o.spec_path.empty() ? DefaultTuneSpecPath() : o.spec_path;
  const TuningSpec spec = ReadTuningSpec(spec_path, o.config_path);
  TuneOverrides overrides = o.overrides;
  overrides.show_progress = !o.quiet;
  TuneOptions options = TuneOptionsFor(spec, overrides, spec_path);

  // Under mpirun every rank reads the spec (above) itself; ranks > 0 then only simulate their share of each
  // candidate's scenarios, rank 0 runs the optimiser and alone writes files (checkpoint included).
  std::unique_ptr<ScenarioExecutor> executor = MakeScenarioExecutor(options.num_threads);
  RolloutProblem problem(spec);
  if (!executor->IsCoordinator()) {
    executor->Serve(&problem);
    return;
  }
  options.executor = executor.get();
  OutputDirectory out(o.overrides.out_dir, "--out", /*keep_leftover=*/options.resume);
  out.KeepOnFailure();
  SelectResumePoint(out, &options);
  TuneSummary summary;
  {
    const SigintFlag interrupted;
    options.stop_flag = interrupted.get();
    Tune(options, &problem, &summary);
  }

  executor.reset();  // the other ranks stop (and MPI is finalised) before any exit below
  if (summary.history.empty()) {
    std::fprintf(stderr, "t3tune tune: interrupted before the first evaluation finished; nothing written\n");
    std::exit(kExitInterrupted);
  }
  const std::string& out_dir = out.final_path();
  WriteTuneOutputs(out.path(), spec, summary);
  out.Commit();
  std::printf("t3tune tune: %s", summary.FullReport().c_str());
  std::printf("  wrote %s/tuned.json, %s/history.csv, %s/summary.json, %s/session.json\n", out_dir.c_str(),
              out_dir.c_str(), out_dir.c_str(), out_dir.c_str());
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
      "  t3tune tune --out runs/tune --max-evaluations 40     # the default spec (tuning/paper.yaml), all cores\n"
      "  t3tune tune --out runs/tune --max-evaluations 40 --resume   # continue after Ctrl-C\n"
      "  t3tune simulate --params runs/tune/tuned.json --out runs/tuned   # re-simulate the result\n"
      "  printf 'variables: [q0, eta]\\nscenarios:\\n  list: [{name: nominal}]\\n' > spec.yaml\n"
      "  t3tune tune --spec spec.yaml --out runs/mine --threads 2 --seed 3 --max-evaluations 20\n"
      "Spec keys: docs/formats.md#tuning-spec-yaml (tuning/robust.yaml of the sources is a robust example).\n"
      "Under MPI, `mpirun -np 4 t3tune tune --out runs/tune --threads 2` runs 4 ranks x 2 threads.\n"
      "Writes DIR/tuned.json, DIR/history.csv, DIR/summary.json (the result: the same bytes for any --threads and\n"
      "any number of MPI ranks), DIR/session.json (where and how long) and DIR/checkpoint.jsonl, all at the end\n"
      "(until then the run writes into DIR.partial). Ctrl-C stops cleanly (exit status 130) keeping the best so\n"
      "far; --resume (also after a kill) then ends exactly where the uninterrupted run would, with any layout.\n"
      "Algorithms: " + TuneAlgorithmNames() + ".");
  cmd->add_option("--config", opts->config_path, "Base simulation config (YAML); overrides the spec's config:");
  cmd->add_option("--spec", opts->spec_path, "Tuning spec (YAML; default tuning/paper.yaml)");
  cmd->add_option("--out", opts->overrides.out_dir, "Output directory")->required();
  AddThreadsOption(cmd, &opts->overrides.threads, "Threads for the rollouts, per MPI rank (default: all cores)");
  cmd->add_option("--seed", opts->overrides.seed, "Seed of the start design and the stochastic algorithms")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--max-evaluations", opts->overrides.max_evaluations, "Evaluation budget (overrides the spec)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--max-time", opts->overrides.max_time, "Wall-time budget in seconds, 0 = none (overrides the spec)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--algorithm", opts->overrides.algorithm, "NLopt algorithm (overrides the spec)");
  cmd->add_option("--starts", opts->overrides.starts, "Number of starts (overrides the spec)")
      ->check(CLI::Range(1, kMaxTuneStarts));
  cmd->add_option("--checkpoint-interval", opts->overrides.checkpoint_interval,
                  "Seconds between checkpoints, 0 = every evaluation")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--resume", opts->overrides.resume, "Continue from the checkpoint in DIR.partial or DIR (none: start over)");
  cmd->add_flag("--quiet", opts->quiet, "No progress line on stderr");
  cmd->callback([opts] { RunTune(*opts); });
}

}  // namespace t3tune::app
