#include "workflows/table2_experiment.hpp"

#include <algorithm>
#include <chrono>
#include <exception>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>

#include "t3tune/core/input_error.hpp"
#include "t3tune/sim/noise.hpp"
#include "t3tune/sim/rollout.hpp"
#include "t3tune/sim/trajectory.hpp"
#include "t3tune/tune/rollout_problem.hpp"
#include "t3tune/tune/tuner.hpp"
#include "t3tune/tune/tuning_spec.hpp"

#ifdef T3TUNE_WITH_OPENMP
#include <omp.h>
#endif

namespace t3tune {
namespace {

// The per-seed numbers of one rollout, from its recorded trajectory.
struct SeedMetrics {
  double estimation, estimation_early, estimation_late, trivial_early, trivial_late, tracking, tracking_late;
  bool diverged;
};

SeedMetrics MeasureRollout(const RolloutResult& r, const Trajectory& traj, double split) {
  double est[2] = {0, 0}, triv[2] = {0, 0}, trk_late = 0.0;
  long n[2] = {0, 0};
  for (const TrajectoryRow& row : traj.rows) {
    const int w = row.t < split - 1e-12 ? 0 : 1;
    const double err = row.out.fhat - row.f_true;
    est[w] += err * err;
    triv[w] += row.f_true * row.f_true;
    if (w == 1) trk_late += row.e[0] * row.e[0] + row.e[1] * row.e[1] + row.e[2] * row.e[2];
    ++n[w];
  }
  auto rms = [](double sum, long count) { return count > 0 ? std::sqrt(sum / static_cast<double>(count)) : 0.0; };
  return {r.metrics.estimation_rmse, rms(est[0], n[0]), rms(est[1], n[1]), rms(triv[0], n[0]),
          rms(triv[1], n[1]),       r.metrics.tracking_rmse, rms(trk_late, n[1]), r.diverged()};
}

void Summarise(Table2Metric* m) { m->summary = MeanWithInterval(m->values); }

struct CellKey {
  Table2Gains gains;
  NoiseKind kind;
  double intensity;
  int type_index;
};

}  // namespace

const char* Table2GainsToString(Table2Gains g) { return g == Table2Gains::kCommon ? "common" : "tuned"; }
const char* NoiseKindToString(NoiseKind k) { return k == NoiseKind::kProcess ? "process" : "measurement"; }

CsvTable ClosedLoopIdentLog(std::uint64_t seed, const PlantPtr& plant) {
  const ControllerConfig controller = MakeControllerConfig(ControllerPreset::kDefault);
  Scenario scenario;
  scenario.plant = plant;
  scenario.process_noise_variance = 0.05;
  scenario.process_seed = seed;
  RolloutWorkspace ws(controller);
  Trajectory traj;
  const RolloutResult r = Simulate(controller, scenario, &ws, &traj);
  if (r.diverged()) throw std::runtime_error("the logging run diverged: " + r.reason);
  const CsvTable full = TrajectoryToCsv(traj);
  CsvTable log;
  GaussianNoise noise(seed + 100, 1e-4);
  log.AddColumn("t", full.Column("t", "trajectory"));
  std::vector<std::vector<double>> measured(3);
  for (int i = 0; i < 3; ++i) {
    measured[static_cast<size_t>(i)] = full.Column("z" + std::to_string(i + 1), "trajectory");
    for (double& v : measured[static_cast<size_t>(i)]) v += noise.Next();
  }
  for (int i = 0; i < 3; ++i) log.AddColumn("z" + std::to_string(i + 1), measured[static_cast<size_t>(i)]);
  log.AddColumn("u1", full.Column("u1", "trajectory"));
  log.AddColumn("u2", full.Column("u2", "trajectory"));
  for (int i = 0; i < 3; ++i) {
    std::vector<double> e = measured[static_cast<size_t>(i)];
    const std::vector<double>& zd = full.Column("zd" + std::to_string(i + 1), "trajectory");
    for (size_t k = 0; k < e.size(); ++k) e[k] -= zd[k];
    log.AddColumn("e" + std::to_string(i + 1), e);
  }
  log.AddColumn("F_true", full.Column("F_true", "trajectory"));
  return log;
}

IdentifyOptions EstimatorIdentifyOptions(FlsType type) {
  IdentifyOptions io;
  io.type = type;
  io.frame = IdentFrame::kError;
  io.inputs = {"e1", "e3"};
  io.mfs = {5};
  io.num_threads = 1;
  return io;
}

bool Table2Options::IsValid(std::string* why) const {
  if (types.empty()) return (*why = "Table2Options::types is empty"), false;
  if (process_intensities.empty() && measurement_intensities.empty()) {
    return (*why = "Table2Options: both intensity lists are empty"), false;
  }
  for (const std::vector<double>* list : {&process_intensities, &measurement_intensities}) {
    for (double v : *list) {
      if (!(v >= 0.0) || !std::isfinite(v)) return (*why = "Table2Options: each intensity must be >= 0"), false;
    }
  }
  if (seeds < 1) return (*why = "Table2Options::seeds = " + std::to_string(seeds) + "; must be >= 1"), false;
  if (!(initial_error_spread >= 0.0) || !std::isfinite(initial_error_spread)) {
    return (*why = "Table2Options::initial_error_spread must be >= 0"), false;
  }
  if (gains.empty()) return (*why = "Table2Options::gains is empty"), false;
  for (Table2Gains g : gains) {
    if (g == Table2Gains::kTuned && tuning_spec.empty()) {
      return (*why = "Table2Options::tuning_spec is empty but tuned gains were asked for"), false;
    }
  }
  if (tune_evaluations < 1) return (*why = "Table2Options::tune_evaluations must be >= 1"), false;
  if (!(window_split > 0.0 && window_split < scenario.t_final)) {
    return (*why = "Table2Options::window_split must lie inside (0, t_final)"), false;
  }
  if (!identify.IsValid(why)) return false;
  return scenario.IsValid(why) && controller.IsValid(why);
}

double PaperTable2Rmse(FlsType type, double variance) {
  static const double kTable[3][3] = {{0.2653, 1.4714, 7.1021}, {0.2570, 1.0421, 3.8156}, {0.1407, 0.3217, 0.5301}};
  const double kVariances[3] = {0.0, 0.05, 0.1};
  for (int k = 0; k < 3; ++k) {
    if (std::fabs(variance - kVariances[k]) < 1e-12) return kTable[static_cast<int>(type)][k];
  }
  return -1.0;
}

double PaperVarianceAsPerSampleIntensity(double variance) { return variance * 1e-3; }

Table2Result RunTable2Experiment(const IdentLog& log, const Table2Options& o) {
  std::string why;
  if (!o.IsValid(&why)) throw InputError(why);
  const auto start = std::chrono::steady_clock::now();
  Table2Result r;
  r.window_split = o.window_split;
  const int nt = static_cast<int>(o.types.size());

  // Each type identified on its own from the same log, same options; the types in parallel (each fit is
  // single-threaded and independent, so the models are the same whatever the thread count).
  r.identifications.resize(static_cast<size_t>(nt));
  std::vector<std::exception_ptr> failures(static_cast<size_t>(nt));
#ifdef T3TUNE_WITH_OPENMP
  const int id_threads = std::min(nt, o.threads > 0 ? o.threads : omp_get_max_threads());
#pragma omp parallel for num_threads(id_threads) schedule(dynamic, 1)
#endif
  for (int ti = 0; ti < nt; ++ti) {
    try {
      Table2Identification& id = r.identifications[static_cast<size_t>(ti)];
      id.type = o.types[static_cast<size_t>(ti)];
      id.options = o.identify;
      id.options.type = id.type;
      IdentifySummary s;
      id.model = Identify(log, id.options, &s);
      id.train_rmse = s.train_rmse;
      id.validation_rmse = s.validation_rmse;
      id.validation_truth_rmse = s.validation_truth_rmse;
      id.iterations = static_cast<int>(s.solver.iterations.size());
      id.seconds = s.total_seconds;
    } catch (...) {
      failures[static_cast<size_t>(ti)] = std::current_exception();
    }
  }
  for (const std::exception_ptr& f : failures) {
    if (f) std::rethrow_exception(f);
  }

  // The controller of every (gains mode, type).
  std::vector<std::vector<ControllerConfig>> configs;  // [gains][type]
  for (Table2Gains g : o.gains) {
    std::vector<ControllerConfig> per_type;
    for (int ti = 0; ti < nt; ++ti) {
      const FlsModel& model = r.identifications[static_cast<size_t>(ti)].model;
      if (g == Table2Gains::kCommon) {
        ControllerConfig c = o.controller;
        c.SetEstimatorModel(model);
        per_type.push_back(std::move(c));
        continue;
      }
      TuningSpec spec = ReadTuningSpec(o.tuning_spec);
      for (SpecScenario& s : spec.scenarios) s.config.controller.SetEstimatorModel(model);
      spec.options.max_evaluations = o.tune_evaluations;
      spec.options.num_threads = o.threads > 0 ? o.threads : 1;
#ifdef T3TUNE_WITH_OPENMP
      if (o.threads == 0) spec.options.num_threads = omp_get_max_threads();
#endif
      spec.options.checkpoint_path.clear();
      spec.options.show_progress = false;
      RolloutProblem problem(spec);
      TuneSummary tune;
      Tune(spec.options, &problem, &tune);
      ControllerConfig c = problem.ControllerAt(tune.best.x, 0);
      r.tunings.push_back({o.types[static_cast<size_t>(ti)], c.gains, tune.initial_cost(), tune.best_cost(),
                           tune.evaluations});
      per_type.push_back(std::move(c));
    }
    configs.push_back(std::move(per_type));
  }

  std::vector<CellKey> keys;
  for (size_t gi = 0; gi < o.gains.size(); ++gi) {
    for (NoiseKind kind : {NoiseKind::kProcess, NoiseKind::kMeasurement}) {
      const std::vector<double>& list = kind == NoiseKind::kProcess ? o.process_intensities : o.measurement_intensities;
      for (double q : list) {
        for (int ti = 0; ti < nt; ++ti) keys.push_back({o.gains[gi], kind, q, ti});
      }
    }
  }
  const int total = static_cast<int>(keys.size()) * o.seeds;
  std::vector<SeedMetrics> results(static_cast<size_t>(total));
  auto gains_index = [&](Table2Gains g) {
    for (size_t i = 0; i < o.gains.size(); ++i) {
      if (o.gains[i] == g) return i;
    }
    return size_t{0};
  };
#ifdef T3TUNE_WITH_OPENMP
  const int threads = o.threads > 0 ? o.threads : omp_get_max_threads();
#pragma omp parallel num_threads(threads)
#endif
  {
    // One workspace per thread; every identified model has the same grid, types differ in the slices only.
    std::vector<std::unique_ptr<RolloutWorkspace>> ws;
    for (int ti = 0; ti < nt; ++ti) ws.push_back(std::make_unique<RolloutWorkspace>(configs[0][static_cast<size_t>(ti)]));
    Trajectory traj;
#ifdef T3TUNE_WITH_OPENMP
#pragma omp for schedule(dynamic, 1)
#endif
    for (int k = 0; k < total; ++k) {
      const CellKey& key = keys[static_cast<size_t>(k / o.seeds)];
      const std::uint64_t seed = o.first_seed + static_cast<std::uint64_t>(k % o.seeds);
      Scenario s = o.scenario;
      // The seed moves the initial error too, so seeds differ even without noise.
      GaussianNoise initial(seed + 7777777, o.initial_error_spread * o.initial_error_spread);
      for (double& e : s.initial_error) e += initial.Next();
      const double variance = key.intensity / s.ts;
      s.process_noise_variance = key.kind == NoiseKind::kProcess ? variance : 0.0;
      s.measurement_noise_variance = key.kind == NoiseKind::kMeasurement ? variance : 0.0;
      s.process_seed = seed;
      s.measurement_seed = 1000003 + seed;
      const ControllerConfig& c = configs[gains_index(key.gains)][static_cast<size_t>(key.type_index)];
      const RolloutResult res = Simulate(c, s, ws[static_cast<size_t>(key.type_index)].get(), &traj);
      results[static_cast<size_t>(k)] = MeasureRollout(res, traj, o.window_split);
    }
  }
  r.rollouts = total;
  for (size_t ci = 0; ci < keys.size(); ++ci) {
    const CellKey& key = keys[ci];
    Table2Cell cell;
    cell.gains = key.gains;
    cell.kind = key.kind;
    cell.intensity = key.intensity;
    cell.variance = key.intensity / o.scenario.ts;
    cell.type = o.types[static_cast<size_t>(key.type_index)];
    for (int si = 0; si < o.seeds; ++si) {
      const SeedMetrics& m = results[ci * static_cast<size_t>(o.seeds) + static_cast<size_t>(si)];
      cell.estimation.values.push_back(m.estimation);
      cell.estimation_early.values.push_back(m.estimation_early);
      cell.estimation_late.values.push_back(m.estimation_late);
      cell.trivial_early.values.push_back(m.trivial_early);
      cell.trivial_late.values.push_back(m.trivial_late);
      cell.tracking.values.push_back(m.tracking);
      cell.tracking_late.values.push_back(m.tracking_late);
      cell.diverged += m.diverged;
    }
    for (Table2Metric* m : {&cell.estimation, &cell.estimation_early, &cell.estimation_late, &cell.trivial_early,
                            &cell.trivial_late, &cell.tracking, &cell.tracking_late}) {
      Summarise(m);
    }
    if (key.type_index > 0) {
      const Table2Cell& prev = r.cells.back();  // same (gains, kind, intensity), previous type
      cell.compared = true;
      cell.compared_with = prev.type;
      cell.estimation_test = WilcoxonSignedRank(cell.estimation.values, prev.estimation.values);
      cell.tracking_test = WilcoxonSignedRank(cell.tracking.values, prev.tracking.values);
    }
    r.cells.push_back(std::move(cell));
  }
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

const Table2Cell* Table2Result::Find(Table2Gains gains, NoiseKind kind, double intensity, FlsType type) const {
  for (const Table2Cell& c : cells) {
    if (c.gains == gains && c.kind == kind && c.intensity == intensity && c.type == type) return &c;
  }
  return nullptr;
}

namespace {

std::string MeanCi(const Table2Metric& m) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%7.4f +- %-6.4f", m.summary.mean, m.summary.half_width);
  return buf;
}

std::string PValue(const Table2Cell& c, const WilcoxonResult& w) {
  if (!c.compared) return "      -";
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%7.2g", w.p_value);
  return buf;
}

}  // namespace

std::string Table2Result::FormatTable() const {
  std::string out;
  char line[512];
  for (const Table2Identification& id : identifications) {
    std::snprintf(line, sizeof(line),
                  "identified %s from the log: %d rules, validation RMSE vs logged target %.4f, vs clean Delta %.4f "
                  "(%d iterations, %.2f s)\n",
                  FlsTypeToString(id.type), id.model.NumRules(), id.validation_rmse, id.validation_truth_rmse,
                  id.iterations, id.seconds);
    out += line;
  }
  for (const Table2Tuning& t : tunings) {
    std::snprintf(line, sizeof(line), "tuned gains for %s: cost %.4f -> %.4f (%d evaluations)\n",
                  FlsTypeToString(t.type), t.initial_cost, t.best_cost, t.evaluations);
    out += line;
  }
  bool header_needed = true;
  for (size_t i = 0; i < cells.size(); ++i) {
    const Table2Cell& c = cells[i];
    if (i == 0 || c.gains != cells[i - 1].gains || c.kind != cells[i - 1].kind) header_needed = true;
    if (header_needed) {
      std::snprintf(line, sizeof(line),
                    "\n[%s gains, %s noise; mean +- 95 %% interval over %zu seeds; p: paired Wilcoxon vs the row "
                    "above's type]\n",
                    Table2GainsToString(c.gains), NoiseKindToString(c.kind), c.estimation.values.size());
      out += line;
      std::snprintf(line, sizeof(line), "%-9s %-4s | %-17s %7s | %-17s %-17s | %-8s %-8s | %-17s %7s | %s\n",
                    c.kind == NoiseKind::kProcess ? "q[u^2/s]" : "r[u^2 s]", "type", "estimation RMSE", "p",
                    "est. t<2 s", "est. t>=2 s", "0: t<2", "0: t>=2", "tracking RMSE", "p", "div");
      out += line;
      header_needed = false;
    }
    std::snprintf(line, sizeof(line), "%-9.3g %-4s | %s %s | %s %s | %8.4f %8.4f | %s %s | %d\n", c.intensity,
                  FlsTypeToString(c.type), MeanCi(c.estimation).c_str(), PValue(c, c.estimation_test).c_str(),
                  MeanCi(c.estimation_early).c_str(), MeanCi(c.estimation_late).c_str(), c.trivial_early.summary.mean,
                  c.trivial_late.summary.mean, MeanCi(c.tracking).c_str(), PValue(c, c.tracking_test).c_str(),
                  c.diverged);
    out += line;
  }
  return out;
}

CsvTable Table2Result::ToCsv() const {
  CsvTable t;
  std::vector<std::string> names;
  std::vector<std::vector<double>> cols;
  auto col = [&](const std::string& name) -> std::vector<double>& {
    for (size_t i = 0; i < names.size(); ++i) {
      if (names[i] == name) return cols[i];
    }
    names.push_back(name);
    cols.emplace_back();
    return cols.back();
  };
  for (const Table2Cell& c : cells) {
    col("gains").push_back(c.gains == Table2Gains::kCommon ? 0 : 1);
    col("noise").push_back(c.kind == NoiseKind::kProcess ? 0 : 1);
    col("intensity").push_back(c.intensity);
    col("variance").push_back(c.variance);
    col("type").push_back(static_cast<int>(c.type) + 1);
    const std::pair<const char*, const Table2Metric*> metrics[] = {
        {"estimation_rmse", &c.estimation},       {"estimation_rmse_early", &c.estimation_early},
        {"estimation_rmse_late", &c.estimation_late}, {"trivial_rmse_early", &c.trivial_early},
        {"trivial_rmse_late", &c.trivial_late},   {"tracking_rmse", &c.tracking},
        {"tracking_rmse_late", &c.tracking_late}};
    for (const auto& [name, m] : metrics) {
      col(std::string(name) + "_mean").push_back(m->summary.mean);
      col(std::string(name) + "_ci95").push_back(m->summary.half_width);
    }
    col("estimation_p").push_back(c.compared ? c.estimation_test.p_value : -1.0);
    col("tracking_p").push_back(c.compared ? c.tracking_test.p_value : -1.0);
    col("diverged").push_back(c.diverged);
  }
  for (size_t i = 0; i < names.size(); ++i) t.AddColumn(names[i], cols[i]);
  return t;
}

nlohmann::json Table2Result::ToJson() const {
  nlohmann::json j;
  j["rollouts"] = rollouts;
  j["wall_seconds"] = wall_seconds;
  j["window_split"] = window_split;
  j["identifications"] = nlohmann::json::array();
  for (const Table2Identification& id : identifications) {
    j["identifications"].push_back({{"type", FlsTypeToString(id.type)},
                                    {"rules", id.model.NumRules()},
                                    {"train_rmse", id.train_rmse},
                                    {"validation_rmse", id.validation_rmse},
                                    {"validation_truth_rmse", id.validation_truth_rmse},
                                    {"iterations", id.iterations}});
  }
  j["tunings"] = nlohmann::json::array();
  for (const Table2Tuning& t : tunings) {
    j["tunings"].push_back({{"type", FlsTypeToString(t.type)},
                            {"initial_cost", t.initial_cost},
                            {"best_cost", t.best_cost},
                            {"evaluations", t.evaluations}});
  }
  j["cells"] = nlohmann::json::array();
  for (const Table2Cell& c : cells) {
    nlohmann::json cj = {{"gains", Table2GainsToString(c.gains)},
                         {"noise", NoiseKindToString(c.kind)},
                         {"intensity", c.intensity},
                         {"variance", c.variance},
                         {"type", FlsTypeToString(c.type)},
                         {"diverged", c.diverged}};
    const std::pair<const char*, const Table2Metric*> metrics[] = {
        {"estimation_rmse", &c.estimation},       {"estimation_rmse_early", &c.estimation_early},
        {"estimation_rmse_late", &c.estimation_late}, {"trivial_rmse_early", &c.trivial_early},
        {"trivial_rmse_late", &c.trivial_late},   {"tracking_rmse", &c.tracking},
        {"tracking_rmse_late", &c.tracking_late}};
    for (const auto& [name, m] : metrics) {
      cj[name] = {{"mean", m->summary.mean}, {"ci95", m->summary.half_width}, {"per_seed", m->values}};
    }
    if (c.compared) {
      cj["compared_with"] = FlsTypeToString(c.compared_with);
      cj["estimation_p"] = c.estimation_test.p_value;
      cj["tracking_p"] = c.tracking_test.p_value;
    }
    j["cells"].push_back(std::move(cj));
  }
  return j;
}

}  // namespace t3tune
