// t3tune validate --params P.json --spec V.yaml --out DIR [--config C] [--threads N] [--worst K] [--no-plot]
// Monte-Carlo validation of one parameter set over a scenario ensemble (tune/validation.hpp); under mpirun the
// scenarios are spread over the ranks, and the files are the same bytes for any layout.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>

#include "commands.hpp"
#include "t3tune/core/atomic_file.hpp"
#include "t3tune/core/input_error.hpp"
#include "t3tune/core/output_location.hpp"
#include "t3tune/core/json_file.hpp"
#include "t3tune/io/sim_config.hpp"
#include "t3tune/tune/rollout_problem.hpp"
#include "t3tune/tune/scenario_executor.hpp"
#include "t3tune/tune/validation.hpp"
#include "workflows/figure.hpp"

namespace t3tune::app {
namespace {

struct ValidateCliOptions {
  std::string params_path, spec_path, config_path, out_dir;
  int threads = 0, worst = 10;
  bool no_plot = false, resume = false;
};

// The tracking RMSE of the finished rollouts as a step outline over at most 50 equal bins.
void WriteHistogram(const std::string& path, const ValidationResult& r) {
  std::vector<double> v;
  const auto it = std::find(r.term_names.begin(), r.term_names.end(), "tracking_rmse");
  const size_t term = static_cast<size_t>(it - r.term_names.begin());
  for (const ScenarioOutcome& o : r.outcomes) {
    if (!o.diverged && term < o.terms.size() && std::isfinite(o.terms[term])) v.push_back(o.terms[term]);
  }
  if (v.empty()) return;
  const double lo = *std::min_element(v.begin(), v.end()), hi = *std::max_element(v.begin(), v.end());
  const int bins = std::max(1, std::min(50, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(v.size()))))));
  const double width = hi > lo ? (hi - lo) / bins : 1.0;
  std::vector<double> count(static_cast<size_t>(bins), 0.0);
  for (double x : v) count[static_cast<size_t>(std::min(bins - 1, static_cast<int>((x - lo) / width)))] += 1.0;
  FigureSeries outline{"finished rollouts (" + std::to_string(v.size()) + " of " + std::to_string(r.outcomes.size()) +
                           ")",
                       {},
                       {}};
  outline.x.push_back(lo);
  outline.y.push_back(0.0);
  for (int b = 0; b < bins; ++b) {
    for (double edge : {lo + b * width, lo + (b + 1) * width}) {
      outline.x.push_back(edge);
      outline.y.push_back(count[static_cast<size_t>(b)]);
    }
  }
  outline.x.push_back(lo + bins * width);
  outline.y.push_back(0.0);
  WritePngFigure(path, {FigurePanel{"tracking RMSE over the ensemble", "tracking RMSE", "scenarios", {outline}}});
}

void RunValidate(const ValidateCliOptions& o) {
  TuningSpec spec = ReadValidationSpec(o.spec_path, o.config_path);
  // The spec's base controller with the file's gains, as tuning evaluated them (tuned.json or {"gains": ...}).
  const nlohmann::json params = ReadJsonFile(o.params_path);
  for (SpecScenario& m : spec.scenarios) ApplyGainsJson(params, o.params_path, &m.config.controller.gains);
  const unsigned hw = std::thread::hardware_concurrency();
  const int threads = o.threads > 0 ? o.threads : static_cast<int>(hw > 0 ? hw : 1);

  std::unique_ptr<ScenarioExecutor> executor = MakeScenarioExecutor(threads);
  RolloutProblem problem(spec);
  if (!executor->IsCoordinator()) {
    executor->Serve(&problem);
    return;
  }
  // Locked before the rollouts; rank 0 alone writes. A killed run's DIR.partial keeps its progress.
  OutputDirectory out(o.out_dir, "--out", /*keep_leftover=*/o.resume);
  out.KeepOnFailure();
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<ScenarioOutcome> outcomes;
  ExecutorStats stats;
  if (executor->NumProcesses() == 1) {
    // On one process the rollouts go in blocks, each appended to progress.jsonl, which --resume continues
    // from (the newest: DIR.partial's after a kill, else a finished run's in DIR).
    namespace fs = std::filesystem;
    const std::string progress = out.path() + "/progress.jsonl", finished = out.final_path() + "/progress.jsonl";
    if (o.resume && !fs::exists(progress) && fs::exists(finished)) WriteFileAtomic(progress, ReadFileToString(finished));
    const int per_block = 4 * executor->NumThreads();
    outcomes = RunValidationRollouts(&problem, executor->NumThreads(), per_block, progress, o.resume, &stats.rollouts);
  } else {
    if (o.resume) throw InputError("--resume: validate resumes on one process only (run it without mpirun)");
    executor->Prepare(&problem);
    executor->Evaluate({}, &outcomes, [] { return false; });
    stats = executor->Stats();
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const int processes = executor->NumProcesses(), threads_used = executor->NumThreads();
  const std::string layout = executor->Layout();
  executor.reset();  // the other ranks are done

  const ValidationResult result = MakeValidationResult(problem, std::move(outcomes), spec.options.divergence_penalty);
  WriteCsvAtomic(out.path() + "/scenarios.csv", ValidationScenarioTable(result));
  const nlohmann::json summary = ValidationSummaryJson(spec, o.params_path, result, o.worst);
  WriteJsonFileAtomic(out.path() + "/summary.json", summary);
  const double n = static_cast<double>(result.outcomes.size());
  WriteJsonFileAtomic(out.path() + "/session.json",
                      {{"processes", processes},
                       {"threads_per_process", threads_used},
                       {"rollouts", stats.rollouts},
                       {"seconds", seconds},
                       {"rollouts_per_second", seconds > 0.0 ? n / seconds : 0.0},
                       {"bytes_sent", stats.bytes_sent},
                       {"bytes_received", stats.bytes_received},
                       {"coordinator_wait_seconds", stats.wait_seconds}});
  if (!o.no_plot) WriteHistogram(out.path() + "/histogram.png", result);
  out.Commit();

  const nlohmann::json& d = summary.at("diverged");
  const nlohmann::json& rmse = summary.at("tracking_rmse");
  std::printf("t3tune validate: %zu scenarios on %s in %.2f s: diverged %lld (%.4g %%, 95 %% interval %.4g-%.4g %%)",
              result.outcomes.size(), layout.c_str(),
              seconds, result.num_diverged, 100.0 * d.at("rate").get<double>(),
              100.0 * d.at("interval").at("lower").get<double>(), 100.0 * d.at("interval").at("upper").get<double>());
  if (rmse.contains("median")) {
    std::printf("; tracking RMSE median %.4g, q95 %.4g", rmse.at("median").get<double>(), rmse.at("q95").get<double>());
  }
  std::printf("\n  wrote %s/scenarios.csv, summary.json, session.json%s\n", o.out_dir.c_str(),
              o.no_plot ? "" : ", histogram.png");
}

}  // namespace

void AddValidateCommand(CLI::App& app) {
  auto opts = std::make_shared<ValidateCliOptions>();
  CLI::App* cmd = app.add_subcommand("validate", "Monte-Carlo validation of one parameter set over a scenario ensemble");
  cmd->footer(
      "Examples:\n"
      "  printf '{\"gains\": {\"eta\": 0.1}}\\n' > gains.json\n"
      "  printf 'scenarios:\\n  base: {t_final: 2}\\n  generate: {count: 16, seed: 7, initial_error: {uniform: "
      "[[-1, 1], [-0.5, 0.5], [-1, 1]]}}\\n' > v.yaml\n"
      "  t3tune validate --params gains.json --spec v.yaml --out runs/validate\n"
      "Under MPI: `mpirun -np 8 t3tune validate --params P.json --spec V.yaml --out DIR --threads 2`.\n"
      "The spec is a tuning spec (variables optional), usually with a generated ensemble (scenarios.generate).\n"
      "Writes DIR/scenarios.csv, DIR/summary.json (quantiles of tracking RMSE and energy, the diverged rate with\n"
      "its 95 % Wilson interval, the worst scenarios; the same bytes for any --threads and any number of MPI\n"
      "ranks), DIR/session.json (layout, seconds, rollouts per second), DIR/histogram.png and, on one process,\n"
      "DIR/progress.jsonl (the finished scenarios, appended while it runs: --resume continues from it).");
  cmd->add_option("--params", opts->params_path, "Gains to validate: tune's tuned.json or {\"gains\": {...}}")
      ->required();
  cmd->add_option("--spec", opts->spec_path, "Validation spec (YAML; the tuning spec format)")->required();
  cmd->add_option("--out", opts->out_dir, "Output directory")->required();
  cmd->add_option("--config", opts->config_path, "Base simulation config (YAML); overrides the spec's config:");
  cmd->add_option("--threads", opts->threads, "Threads for the rollouts, per MPI rank (default: all cores)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--worst", opts->worst, "How many worst scenarios summary.json lists (default 10)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--no-plot", opts->no_plot, "Do not draw histogram.png (no gnuplot needed)");
  cmd->add_flag("--resume", opts->resume,
                "Continue a killed run into the same --out: the scenarios in its progress.jsonl are not simulated "
                "again (one process only)");
  cmd->callback([opts] { RunValidate(*opts); });
}

}  // namespace t3tune::app
