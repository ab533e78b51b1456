#include "workflows/main_job.hpp"

#include <chrono>
#include <cstdarg>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "t3tune/deploy/c_code.hpp"
#include "t3tune/deploy/controller_c_generator.hpp"
#include "t3tune/deploy/parameter_file.hpp"
#include "t3tune/dynamics/model_plant.hpp"
#include "t3tune/ident/bootstrap_ensemble.hpp"
#include "t3tune/ident/identify.hpp"
#include "t3tune/ident/model_selection.hpp"
#include "t3tune/core/atomic_file.hpp"
#include "t3tune/core/csv_table.hpp"
#include "t3tune/core/input_error.hpp"
#include "t3tune/core/json_file.hpp"
#include "t3tune/io/model_file.hpp"
#include "workflows/data_driven_guard.hpp"
#include "workflows/html_report.hpp"
#include "workflows/model_plots.hpp"
#include "workflows/oracle_benchmark.hpp"
#include "workflows/run_plots.hpp"
#include "workflows/table2_experiment.hpp"
#include "t3tune/sim/noise.hpp"
#include "t3tune/sim/rollout.hpp"
#include "t3tune/tune/aggregate.hpp"
#include "t3tune/tune/rollout_problem.hpp"
#include "t3tune/tune/scenario_executor.hpp"
#include "t3tune/tune/tune_outputs.hpp"
#include "t3tune/tune/tuning_spec.hpp"

#ifdef T3TUNE_WITH_OPENMP
#include <omp.h>
#endif

namespace t3tune {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) { return std::chrono::duration<double>(Clock::now() - since).count(); }

void Progress(const char* what) { std::fprintf(stderr, "t3tune run: %s\n", what); }

std::string Line(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
std::string Line(const char* fmt, ...) {
  char buf[512];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buf, sizeof(buf), fmt, args);
  va_end(args);
  return std::string(buf) + "\n";
}

// Step 1: T1/T2/T3 on the committed logs, validation RMSE against F_true.
std::string IdentificationTable(const MainJobOptions& o, MainJobReport* report) {
  const char* kLogs[3] = {"case_study_var0.csv", "case_study_var0.05.csv", "case_study_var0.1.csv"};
  const double kVariance[3] = {0.0, 0.05, 0.1};
  std::string text =
      "Identification (committed logs, F + d on inputs z1, z2, z3, t; 2x5x2x8 MFs; validation RMSE vs F_true):\n";
  text += Line("  %-8s | %-17s | %-17s | %-17s", "variance", "T1 (paper)", "T2 (paper)", "T3 (paper)");
  CsvTable table;
  std::vector<double> col_var, col_type, col_rmse, col_paper;
  for (int v = 0; v < 3; ++v) {
    const std::string path = o.datasets_dir + "/" + kLogs[v];
    const IdentLog log = ReadIdentLog(path);
    char row[256];
    int len = std::snprintf(row, sizeof(row), "  %-8g |", kVariance[v]);
    for (int k = 0; k < 3; ++k) {
      IdentifyOptions io = CaseStudyIdentifyOptions(static_cast<FlsType>(k));
      IdentifySummary s;
      Identify(log, io, &s);
      len += std::snprintf(row + len, sizeof(row) - static_cast<size_t>(len), " %7.4f (%6.4f)  |",
                           s.validation_truth_rmse, PaperTable2Rmse(io.type, kVariance[v]));
      col_var.push_back(kVariance[v]);
      col_type.push_back(k + 1);
      col_rmse.push_back(s.validation_truth_rmse);
      col_paper.push_back(PaperTable2Rmse(io.type, kVariance[v]));
    }
    text += std::string(row) + "\n";
  }
  table.AddColumn("variance", col_var);
  table.AddColumn("type", col_type);
  table.AddColumn("validation_rmse_vs_truth", col_rmse);
  table.AddColumn("paper_rmse", col_paper);
  const std::string path = o.out_dir + "/identification/table.csv";
  WriteCsvAtomic(path, table);
  report->artefacts.push_back(path);
  return text;
}

// Step 2a: the robot log (ClosedLoopIdentLog: process noise in the loop, measurement noise on the logged z).
std::string WriteRobotLog(const MainJobOptions& o, MainJobReport* report) {
  const std::string path = o.out_dir + "/identification/robot_log.csv";
  WriteCsvAtomic(path, ClosedLoopIdentLog(o.seed));
  report->artefacts.push_back(path);
  return path;
}

// Step 2b: the controller's estimator from the log, in error coordinates.
FlsModel IdentifyEstimator(const MainJobOptions& o, const std::string& log_path, MainJobReport* report,
                           std::string* text) {
  const IdentLog log = ReadIdentLog(log_path);
  const IdentifyOptions io = EstimatorIdentifyOptions(FlsType::kT3);
  IdentifySummary s;
  FlsModel m = Identify(log, io, &s);
  const std::string path = o.out_dir + "/identification/estimator_model.json";
  WriteModelFile(path, m);
  WriteJsonFileAtomic(o.out_dir + "/identification/estimator_report.json", s.ToJson());
  report->artefacts.push_back(path);
  report->artefacts.push_back(o.out_dir + "/identification/estimator_report.json");
  *text += Line("Estimator identified from the closed-loop robot log (T3, inputs e1, e3, 5 x 5 MFs, error frame):");
  *text += Line("  validation RMSE vs logged target %.4f, vs the clean Delta %.4f (%d samples, %.2f s)",
                s.validation_rmse, s.validation_truth_rmse, s.num_samples, s.total_seconds);
  return m;
}


constexpr const char* kPlantLog = "case_study_var0.05.csv";

// Step 3: F + d of the robot identified from its committed log, by cross-validated selection. The log's
// F_true column is never read here (only the report's holdout check against it, after the choice).
FlsModel IdentifyPlantModel(const MainJobOptions& o, int threads, MainJobReport* report, std::string* text) {
  const std::string log_path = o.datasets_dir + "/" + kPlantLog;
  const IdentLog log = ReadIdentLog(log_path);
  const SelectionOptions so = PlantSelectionOptions(threads);
  const IdentData data = PrepareIdentData(log, so.base.inputs, so.base.differentiator, so.base.split);
  const SelectionResult r = SelectModel(data, so);
  const std::string dir = o.out_dir + "/identification/";
  WriteModelFile(dir + "plant_model.json", r.model);
  WriteFileAtomic(dir + "plant_candidates.csv", r.TableCsv());
  WriteJsonFileAtomic(dir + "plant_selection.json", r.ToJson());
  for (const char* f : {"plant_model.json", "plant_candidates.csv", "plant_selection.json"}) report->artefacts.push_back(dir + f);
  const CandidateResult& c = r.candidates[static_cast<size_t>(r.chosen)];
  *text += Line("Plant model F + d identified from the robot's log (%s, inputs z1, z2, z3, t; selection over", kPlantLog);
  *text += Line("  t1/t2/t3 x 2, 3 MFs x 3 regularisations, %d folds of 0.5 s blocks, %.1f s):", so.folds, r.seconds);
  *text += Line("  chosen %s, cross-validation RMSE %.4f +- %.4f; holdout RMSE vs F_true %.4f",
                c.candidate.Name().c_str(), c.mean_rmse, c.std_rmse, r.summary.validation_truth_rmse);
  report->plant_model_name = c.candidate.Name();
  report->plant_model_seconds = r.seconds;
  // Bootstrap refits of the chosen candidate: the first ensemble_models are the tuning ensemble, the next
  // guard_models are held out for the guard (model k is seeded by (seed, k): the same with or without an
  // ensemble).
  BootstrapOptions b;
  b.num_models = o.ensemble_models + o.guard_models;
  b.seed = o.seed;
  b.num_threads = threads;
  IdentifyOptions fit = r.chosen_options;
  fit.num_threads = 1;
  const auto start = Clock::now();
  std::vector<FlsModel> models;
  if (b.num_models > 0) models = BootstrapEnsemble(data, fit, b).models;
  report->ensemble.assign(models.begin(), models.begin() + o.ensemble_models);
  report->held_out.assign(models.begin() + o.ensemble_models, models.end());
  *text += Line("  bootstrap: %d refits of the chosen candidate on resampled 0.5 s blocks (seed %llu, %.1f s): %d to tune"
                " over, %d held out for the guard", b.num_models, static_cast<unsigned long long>(b.seed), Seconds(start),
                o.ensemble_models, o.guard_models);
  return r.model;
}

}  // namespace

SelectionOptions PlantSelectionOptions(int threads) {
  SelectionOptions o;
  o.base = CaseStudyIdentifyOptions(FlsType::kT1);
  o.base.num_threads = threads;
  o.types = {FlsType::kT1, FlsType::kT2, FlsType::kT3};
  o.mfs = {2, 3};
  o.regularisations = {1e-8, 1e-4, 1e-2};
  o.folds = 5;
  o.seed = 1;
  o.num_threads = threads;
  return o;
}

TuningSpec SpecOnPlants(const TuningSpec& spec, const std::vector<PlantPtr>& plants) {
  TuningSpec out = spec;
  out.scenarios.clear();
  for (size_t p = 0; p < plants.size(); ++p) {
    for (const SpecScenario& s : spec.scenarios) {
      SpecScenario m = s;
      m.config.scenario.plant = plants[p];
      if (plants.size() > 1) m.name = "model_" + std::to_string(p) + "/" + s.name;
      out.scenarios.push_back(std::move(m));
    }
  }
  return out;
}

MainJobSide EvaluateSpec(const TuningSpec& spec, const std::vector<double>& x, int threads) {
  RolloutProblem problem(spec);
  std::unique_ptr<ScenarioExecutor> executor = MakeThreadExecutor(threads);
  executor->Prepare(&problem);
  std::vector<ScenarioOutcome> outcomes;
  executor->Evaluate(x, &outcomes, [] { return false; });
  std::vector<double> costs;
  MainJobSide side;
  int finished = 0;
  for (const ScenarioOutcome& out : outcomes) {
    costs.push_back(PenalizedScenarioCost(out, spec.options.divergence_penalty));
    if (out.diverged) {
      ++side.diverged;
      continue;
    }
    side.tracking_rmse += out.terms[0];  // RolloutProblem::TermNames()[0] = tracking_rmse
    ++finished;
  }
  side.cost = AggregateCosts(costs, spec.options.aggregate, spec.options.quantile);
  side.tracking_rmse = finished > 0 ? side.tracking_rmse / finished : std::nan("");
  return side;
}

namespace {

// Tunes `spec` from its initial gains; returns the best point.
TuneSummary TuneOn(const MainJobOptions& o, int threads, TuningSpec spec, const std::string& out_dir,
                   MainJobReport* report) {
  spec.options.max_evaluations = o.tune_evaluations;
  spec.options.num_threads = threads;
  spec.options.seed = o.seed;
  spec.options.checkpoint_path = out_dir + "/checkpoint.jsonl";
  RolloutProblem problem(spec);
  TuneSummary tune;
  Tune(spec.options, &problem, &tune);
  WriteTuneOutputs(out_dir, spec, tune);
  for (const char* f : {"tuned.json", "history.csv", "summary.json"}) report->artefacts.push_back(out_dir + "/" + f);
  return tune;
}

std::string GuardLines(const GuardResult& g) {
  std::string text = Line("Guard (the tuned gains must beat the defaults on every plant the tuner never saw; truth not read):");
  for (const GuardPlantCosts& p : g.plants) {
    text += Line("  %-28s default %-10.4f chosen %-10.4f", p.plant.c_str(), p.default_cost, p.chosen_cost);
  }
  return text + Line("  %s", g.Summary().c_str());
}

std::string SideBySideRow(const char* label, const MainJobSide& model, const MainJobSide& truth) {
  return Line("  %-16s %-10.4f %-10.4f %+-9.4f %-10.4f %-10.4f %+-9.4f %d", label, model.cost, truth.cost,
              truth.cost - model.cost, model.tracking_rmse, truth.tracking_rmse,
              truth.tracking_rmse - model.tracking_rmse, truth.diverged);
}

}  // namespace

bool MainJobOptions::IsValid(std::string* why) const {
  if (out_dir.empty()) return (*why = "MainJobOptions::out_dir is empty"), false;
  if (tune_evaluations < 1) return (*why = "MainJobOptions::tune_evaluations must be >= 1"), false;
  if (compare_seeds < 1) return (*why = "MainJobOptions::compare_seeds must be >= 1"), false;
  if (threads < 0) return (*why = "MainJobOptions::threads must be >= 0"), false;
  if (ensemble_models < 0) return (*why = "MainJobOptions::ensemble_models must be >= 0"), false;
  if (guard_models < 0) return (*why = "MainJobOptions::guard_models must be >= 0"), false;
  if (guard_candidates < 1) return (*why = "MainJobOptions::guard_candidates must be >= 1"), false;
  if (!(ensemble_quantile >= 0.0 && ensemble_quantile <= 1.0)) return (*why = "MainJobOptions::ensemble_quantile must be in [0, 1]"), false;
  return true;
}

MainJobReport RunMainJob(const MainJobOptions& options) {
  MainJobOptions o = options;
  std::string why;
  if (!o.IsValid(&why)) throw InputError(why);
  if (o.spec_path.empty()) o.spec_path = std::string(T3TUNE_SOURCE_DIR) + "/tuning/paper.yaml";
  if (o.datasets_dir.empty()) o.datasets_dir = std::string(T3TUNE_SOURCE_DIR) + "/datasets";
  int threads = o.threads;
#ifdef T3TUNE_WITH_OPENMP
  if (threads == 0) threads = omp_get_max_threads();
#else
  threads = 1;
#endif
  const auto start = Clock::now();
  MainJobReport report;
  std::string& text = report.text;
  text += Line("t3tune main job: the paper's case study (F = z1 + z2^2 + z3, d = sin(0.1 pi t), T = 10 s), tuned on a model\n"
               "identified from the robot's log and validated on the true plant");
  text += "\n";

  if (o.identification_table) {
    Progress("identifying T1/T2/T3 models of the committed logs ...");
    text += IdentificationTable(o, &report) + "\n";
  }
  Progress("logging a closed-loop run and identifying the estimator ...");
  const std::string log_path = WriteRobotLog(o, &report);
  const FlsModel estimator = IdentifyEstimator(o, log_path, &report, &text);
  text += "\n";

  Progress("identifying the plant's F + d from its log (selection) ...");
  const FlsModel plant_model = IdentifyPlantModel(o, threads, &report, &text);
  text += "\n";

  // The tuner sees the identified model only: every scenario's plant is the model (the reference's zd3
  // integrates the plant's F, so it follows the model too); the estimator is seeded from the robot log.
  Progress("tuning the gains on the identified model ...");
  TuningSpec truth_spec = ReadTuningSpec(o.spec_path);
  for (SpecScenario& s : truth_spec.scenarios) s.config.controller.SetEstimatorModel(estimator);
  const std::string model_path = o.out_dir + "/identification/plant_model.json";
  const TuningSpec model_spec = SpecOnPlants(truth_spec, {std::make_shared<ModelPlant>(plant_model, model_path)});
  const TuneSummary tune = TuneOn(o, threads, model_spec, o.out_dir + "/tune", &report);
  text += Line("Tuning on the identified model (%s, %zu scenarios, plant: the model; %d evaluations, %.1f s on %d threads):",
               o.spec_path.c_str(), model_spec.scenarios.size(), tune.evaluations, tune.wall_seconds, threads);
  text += Line("  cost on the model: default gains %.4f -> tuner's best %.4f (%.1f %% lower)", tune.initial_cost(),
               tune.best_cost(), 100.0 * (1.0 - tune.best_cost() / tune.initial_cost()));

  Progress("checking the tuned gains on the guard's validation plants ...");
  const std::vector<std::pair<std::string, PlantPtr>> guard_plants = GuardPlants(plant_model, report.held_out);
  GuardOptions guard_options;
  guard_options.candidates = o.guard_candidates;
  report.guard = GuardTunedGains(truth_spec, guard_plants, tune, guard_options, threads);
  text += GuardLines(report.guard);
  RolloutProblem problem(model_spec);
  const ControllerConfig default_controller = problem.ControllerAt(tune.initial.x, 0);
  const ControllerConfig tuned_controller = problem.ControllerAt(report.guard.x, 0);

  Progress("validating the default and the tuned gains on the true plant ...");
  report.default_model = EvaluateSpec(model_spec, tune.initial.x, threads);
  report.tuned_model = EvaluateSpec(model_spec, report.guard.x, threads);
  report.default_truth = EvaluateSpec(truth_spec, tune.initial.x, threads);
  report.tuned_truth = EvaluateSpec(truth_spec, report.guard.x, threads);
  report.unguarded_truth = EvaluateSpec(truth_spec, tune.best.x, threads);
  report.default_cost = report.default_truth.cost;
  report.tuned_cost = report.tuned_truth.cost;
  text += Line("Validation on the true plant (the spec's %zu scenarios; cost = the spec's objective, tracking = mean",
               truth_spec.scenarios.size());
  text += Line("  tracking RMSE; gap = truth - model):");
  text += Line("  %-16s %-10s %-10s %-9s %-10s %-10s %-9s %s", "gains", "cost:model", "truth", "gap",
               "track:model", "truth", "gap", "diverged");
  text += SideBySideRow("default", report.default_model, report.default_truth);
  text += SideBySideRow("tuned (model)", report.tuned_model, report.tuned_truth);
  if (report.guard.evaluation != tune.best_evaluation) {
    text += SideBySideRow("tuner's best", EvaluateSpec(model_spec, tune.best.x, threads), report.unguarded_truth);
    text += Line("  (tuner's best: the unguarded pick, rejected by the guard; shown for the record)");
  }
  if (!report.ensemble.empty()) {
    std::vector<PlantPtr> plants;
    for (size_t k = 0; k < report.ensemble.size(); ++k) {
      plants.push_back(std::make_shared<ModelPlant>(report.ensemble[k], "bootstrap model " + std::to_string(k)));
    }
    Progress("tuning the gains over the bootstrap ensemble ...");
    TuningSpec ensemble_spec = SpecOnPlants(truth_spec, plants);
    ensemble_spec.options.aggregate = TuneAggregate::kQuantile;  // robust: a high quantile of the member x scenario costs
    ensemble_spec.options.quantile = o.ensemble_quantile;
    const TuneSummary et = TuneOn(o, threads, ensemble_spec, o.out_dir + "/tune_ensemble", &report);
    report.ensemble_guard = GuardTunedGains(truth_spec, guard_plants, et, guard_options, threads);
    report.ensemble_model = EvaluateSpec(ensemble_spec, report.ensemble_guard.x, threads);
    report.ensemble_truth = EvaluateSpec(truth_spec, report.ensemble_guard.x, threads);
    text += SideBySideRow("tuned (ensemble)", report.ensemble_model, report.ensemble_truth);
    text += Line("  (ensemble: %zu models x %zu scenarios, aggregate: quantile %.2f, %d evaluations, %.1f s; its model side"
                 " is the ensemble's; guard: %s)", report.ensemble.size(), truth_spec.scenarios.size(),
                 o.ensemble_quantile, et.evaluations, et.wall_seconds, report.ensemble_guard.Summary().c_str());
    text += Line("  model-to-truth cost gap: single model %+.4f, ensemble %+.4f (%s)",
                 report.tuned_truth.cost - report.tuned_model.cost, report.ensemble_truth.cost - report.ensemble_model.cost,
                 std::fabs(report.ensemble_truth.cost - report.ensemble_model.cost) <
                         std::fabs(report.tuned_truth.cost - report.tuned_model.cost)
                     ? "the ensemble narrows it"
                     : "the ensemble does not narrow it");
  }
  text += Line("  truth cost: default gains %.4f -> tuned on the model %.4f (%.1f %% lower)", report.default_cost,
               report.tuned_cost, 100.0 * (1.0 - report.tuned_cost / report.default_cost));

  Progress("exporting the tuned controller ...");
  ParameterFile pf;
  pf.controller = tuned_controller;
  pf.provenance.spec = o.spec_path;
  pf.provenance.seed = o.seed;
  pf.provenance.cost = tune.history[static_cast<size_t>(report.guard.evaluation)].cost;  // on the model, the guard's pick
  pf.provenance.date = UtcTimestamp();
  pf.provenance.source = "t3tune run";
  const std::string params_path = o.out_dir + "/export/t3tune_controller_params.json";
  WriteParameterFile(params_path, pf);
  report.artefacts.push_back(params_path);
  CCodeOptions co;
  co.name = "t3tune_controller";
  co.provenance = "tuned by t3tune run; parameters: " + params_path;
  for (const std::string& p : WriteCCode(o.out_dir + "/export", GenerateControllerC(tuned_controller, co), false)) {
    report.artefacts.push_back(p);
  }

  Progress("simulating the case study with the default and the tuned controller ...");
  SimConfig base = DefaultSimConfig(ControllerPreset::kDefault);
  std::vector<LabelledTable> runs;
  text += Line("Case study (e(0) = [1, 0, 1], no noise; the oracle rows are given the true Delta: the limit):");
  text += Line("  %-8s %-10s %-14s %-10s %-10s %-10s", "gains", "status", "tracking_rmse", "energy", "peak_u",
               "saturated");
  for (int k = 0; k < 2; ++k) {
    const ControllerConfig& c = k == 0 ? default_controller : tuned_controller;
    const char* label = k == 0 ? "default" : "tuned";
    RolloutWorkspace ws(c);
    Trajectory traj;
    const RolloutResult r = Simulate(c, base.scenario, &ws, &traj);
    text += Line("  %-8s %-10s %-14.4f %-10.3f %-10.3f %.2f %%", label, RolloutStatusToString(r.status),
                 r.metrics.tracking_rmse, r.metrics.energy, r.metrics.peak_u, 100.0 * r.metrics.saturated_fraction);
    (k == 0 ? report.default_tracking_rmse : report.tuned_tracking_rmse) = r.metrics.tracking_rmse;
    (k == 0 ? report.default_energy : report.tuned_energy) = r.metrics.energy;
    const std::string path = o.out_dir + "/simulate/" + label + "_trajectory.csv";
    CsvTable csv = TrajectoryToCsv(traj);
    WriteCsvAtomic(path, csv);
    report.artefacts.push_back(path);
    runs.push_back({label, path, std::move(csv)});
  }
  for (bool best : {false, true}) {
    OracleOptions oo = best ? BestOracleOptions() : OracleOptions();
    if (!best) oo.target = OracleTarget::kSpread;  // with the default preset's P, q0, b_reg
    const OracleTarget target = oo.target;
    const OracleResult r = RunOracle(base.scenario, oo);
    text += Line("  %-8s %-10s %-14.4f %-10.3f %-10.3f %.2f %%  (oracle, target %s; t >= 2 s: %.4f)", "oracle",
                 r.diverged ? "diverged" : "ok", r.metrics.tracking_rmse, r.metrics.energy, r.metrics.peak_u,
                 100.0 * r.metrics.saturated_fraction, OracleTargetToString(target), r.tracking_rmse_late);
  }

  Progress("running the Table 2 experiment ...");
  Table2Options t2;  // common (default-preset) gains; each type identified from the robot log
  t2.seeds = o.compare_seeds;
  t2.threads = threads;
  const Table2Result table2 = RunTable2Experiment(ReadIdentLog(log_path), t2);
  WriteCsvAtomic(o.out_dir + "/compare/table2.csv", table2.ToCsv());
  WriteJsonFileAtomic(o.out_dir + "/compare/table2.json", table2.ToJson());
  report.artefacts.push_back(o.out_dir + "/compare/table2.csv");
  report.artefacts.push_back(o.out_dir + "/compare/table2.json");
  text += "\n" + Line("Table 2 in closed loop (common default gains, each type identified from the robot log, %d seeds):",
                      o.compare_seeds) +
          table2.FormatTable();

  if (o.plots) {
    Progress("drawing the figures ...");
    std::vector<std::string> figs = PlotTrajectories(runs, o.out_dir + "/plots");
    PlotModelMembership(estimator, o.out_dir + "/plots/membership.png");
    figs.push_back(o.out_dir + "/plots/membership.png");
    figs.push_back(PlotTuningHistory({"history", o.out_dir + "/tune/history.csv", TuneHistoryTable(tune)},
                                     o.out_dir + "/plots"));
    figs.push_back(PlotTable2({"table2", "table2", table2.ToCsv()}, o.out_dir + "/plots"));
    report.artefacts.insert(report.artefacts.end(), figs.begin(), figs.end());
    // Paths in the report are relative to its directory: it is written before the directory gets its name.
    text += "\nPlots: plots/ (errors, inputs, sliding, estimate, membership, tuning_history, table2)\n";
  }
  text += Line("Export: export/t3tune_controller_params.json and export/t3tune_controller.{h,c}");
  text += Line("Done in %.1f s.", Seconds(start));
  WriteFileAtomic(o.out_dir + "/report.txt", text);
  report.artefacts.push_back(o.out_dir + "/report.txt");
  report.artefacts.push_back(WriteHtmlReport(o.out_dir, report));  // the page embeds the figures, links the rest
  return report;
}

}  // namespace t3tune
