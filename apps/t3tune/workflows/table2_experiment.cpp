#include "workflows/table2_experiment.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "t3tune/sim/rollout.hpp"

#ifdef T3TUNE_WITH_OPENMP
#include <omp.h>
#endif

namespace t3tune {
namespace {

void MeanStd(const std::vector<double>& v, double* mean, double* std_dev) {
  double s = 0.0;
  for (double x : v) s += x;
  *mean = v.empty() ? 0.0 : s / static_cast<double>(v.size());
  double q = 0.0;
  for (double x : v) q += (x - *mean) * (x - *mean);
  *std_dev = v.size() > 1 ? std::sqrt(q / static_cast<double>(v.size() - 1)) : 0.0;
}

}  // namespace

bool Table2Options::IsValid(std::string* why) const {
  if (types.empty()) return (*why = "Table2Options::types is empty"), false;
  if (variances.empty()) return (*why = "Table2Options::variances is empty"), false;
  for (double v : variances) {
    if (!(v >= 0.0) || !std::isfinite(v)) return (*why = "Table2Options::variances: each must be >= 0"), false;
  }
  if (seeds < 1) return (*why = "Table2Options::seeds = " + std::to_string(seeds) + "; must be >= 1"), false;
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

Table2Result RunTable2Experiment(const Table2Options& o) {
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument(why);
  const auto start = std::chrono::steady_clock::now();
  const int nt = static_cast<int>(o.types.size()), nv = static_cast<int>(o.variances.size());
  std::vector<ControllerConfig> configs;
  for (FlsType type : o.types) {
    ControllerConfig c = o.controller;
    FlsModel m = DefaultEstimatorModel(type);
    // Keep the configured estimator's inputs and grid; only the type (and its slices, ties) changes.
    if (o.controller.estimator.model.NumInputs() > 0) {
      m = o.controller.estimator.model;
      m.type = type;
      m.slices = FlsModel::DefaultSlices(type);
      for (FlsInput& in : m.inputs) {
        if (type == FlsType::kT1) in.lower_widths = in.upper_widths;
      }
      if (type == FlsType::kT1) m.lower_rules = m.upper_rules;
    }
    c.SetEstimatorModel(m);
    configs.push_back(std::move(c));
  }
  const int total = nt * nv * o.seeds;
  std::vector<RolloutResult> results(static_cast<size_t>(total));
#ifdef T3TUNE_WITH_OPENMP
  const int threads = o.threads > 0 ? o.threads : omp_get_max_threads();
#pragma omp parallel num_threads(threads)
#endif
  {
    // One workspace per thread and estimator type (sizes differ between types only through the slices).
    std::vector<std::unique_ptr<RolloutWorkspace>> ws;
    for (const ControllerConfig& c : configs) ws.push_back(std::make_unique<RolloutWorkspace>(c));
#ifdef T3TUNE_WITH_OPENMP
#pragma omp for schedule(dynamic, 1)
#endif
    for (int k = 0; k < total; ++k) {
      const int ti = k / (nv * o.seeds), vi = (k / o.seeds) % nv, si = k % o.seeds;
      Scenario s = o.scenario;
      s.process_noise_variance = o.variances[static_cast<size_t>(vi)];
      s.process_seed = o.first_seed + static_cast<std::uint64_t>(si);
      s.measurement_seed = 1000003 + o.first_seed + static_cast<std::uint64_t>(si);
      results[static_cast<size_t>(k)] = Simulate(configs[static_cast<size_t>(ti)], s, ws[static_cast<size_t>(ti)].get());
    }
  }
  Table2Result r;
  r.rollouts = total;
  for (int ti = 0; ti < nt; ++ti) {
    for (int vi = 0; vi < nv; ++vi) {
      Table2Cell cell{o.types[static_cast<size_t>(ti)], o.variances[static_cast<size_t>(vi)], 0, 0, 0, 0, 0, {}, {}};
      for (int si = 0; si < o.seeds; ++si) {
        const RolloutResult& res = results[static_cast<size_t>((ti * nv + vi) * o.seeds + si)];
        cell.estimation.push_back(res.metrics.estimation_rmse);
        cell.tracking.push_back(res.metrics.tracking_rmse);
        cell.diverged += res.diverged();
      }
      MeanStd(cell.estimation, &cell.estimation_mean, &cell.estimation_std);
      MeanStd(cell.tracking, &cell.tracking_mean, &cell.tracking_std);
      r.cells.push_back(std::move(cell));
    }
  }
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

std::string Table2Result::FormatTable() const {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof(line), "%-4s %8s | %-17s %8s | %-17s | %s\n", "type", "variance", "estimation RMSE",
                "paper", "tracking RMSE", "diverged");
  out += line;
  for (const Table2Cell& c : cells) {
    const double paper = PaperTable2Rmse(c.type, c.variance);
    char paper_text[16] = "-";
    if (paper >= 0.0) std::snprintf(paper_text, sizeof(paper_text), "%.4f", paper);
    std::snprintf(line, sizeof(line), "%-4s %8.3g | %7.4f +- %-6.4f %8s | %7.4f +- %-6.4f | %d/%zu\n",
                  FlsTypeToString(c.type), c.variance, c.estimation_mean, c.estimation_std, paper_text,
                  c.tracking_mean, c.tracking_std, c.diverged, c.estimation.size());
    out += line;
  }
  return out;
}

CsvTable Table2Result::ToCsv() const {
  CsvTable t;
  std::vector<double> type, var, em, es, tm, tsd, paper, div;
  for (const Table2Cell& c : cells) {
    type.push_back(static_cast<int>(c.type) + 1);
    var.push_back(c.variance);
    em.push_back(c.estimation_mean);
    es.push_back(c.estimation_std);
    tm.push_back(c.tracking_mean);
    tsd.push_back(c.tracking_std);
    paper.push_back(PaperTable2Rmse(c.type, c.variance));
    div.push_back(c.diverged);
  }
  t.AddColumn("type", type);
  t.AddColumn("variance", var);
  t.AddColumn("estimation_rmse_mean", em);
  t.AddColumn("estimation_rmse_std", es);
  t.AddColumn("tracking_rmse_mean", tm);
  t.AddColumn("tracking_rmse_std", tsd);
  t.AddColumn("paper_rmse", paper);
  t.AddColumn("diverged", div);
  return t;
}

nlohmann::json Table2Result::ToJson() const {
  nlohmann::json j;
  j["rollouts"] = rollouts;
  j["wall_seconds"] = wall_seconds;
  j["cells"] = nlohmann::json::array();
  for (const Table2Cell& c : cells) {
    const double paper = PaperTable2Rmse(c.type, c.variance);
    j["cells"].push_back({{"type", FlsTypeToString(c.type)},
                          {"variance", c.variance},
                          {"estimation_rmse_mean", c.estimation_mean},
                          {"estimation_rmse_std", c.estimation_std},
                          {"tracking_rmse_mean", c.tracking_mean},
                          {"tracking_rmse_std", c.tracking_std},
                          {"paper_rmse", paper >= 0.0 ? nlohmann::json(paper) : nlohmann::json(nullptr)},
                          {"diverged", c.diverged},
                          {"estimation_rmse", c.estimation},
                          {"tracking_rmse", c.tracking}});
  }
  return j;
}

}  // namespace t3tune
