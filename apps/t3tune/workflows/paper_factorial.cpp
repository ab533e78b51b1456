#include "workflows/paper_factorial.hpp"

#include <cmath>
#include <cstdio>

#include "t3tune/sim/rollout.hpp"
#include "workflows/figure.hpp"

#ifdef T3TUNE_WITH_OPENMP
#include <omp.h>
#endif

namespace t3tune {

const char* const kPaperFactorNames[kPaperFactors] = {"zeta", "optimal", "delta", "anti_windup", "s_over_m"};

ControllerConfig PaperFactorialConfig(int levels) {
  ControllerConfig c = MakeControllerConfig(ControllerPreset::kPaper);
  auto level = [&](int f) { return (levels >> f) & 1; };
  c.compensator_zeta = level(0) == 0;
  c.optimal_inputs = level(1) == 0 ? OptimalInputs::kU1 : OptimalInputs::kBoth;
  c.gains.SetUnchecked(GainId::kDelta, level(2) == 0 ? 0.001 : 1.0);
  c.anti_windup = level(3) == 1;
  c.gains.SetUnchecked(GainId::kSOverM, level(4) == 0 ? 2.0 : 5.0 / 3.0);
  return c;
}

PaperFactorialResult RunPaperFactorial(const Scenario& scenario, int threads) {
  constexpr int kRuns = 1 << kPaperFactors;
  PaperFactorialResult r;
  r.runs.resize(kRuns);
#ifdef T3TUNE_WITH_OPENMP
#pragma omp parallel for num_threads(threads > 0 ? threads : omp_get_max_threads()) schedule(dynamic, 1)
#endif
  for (int k = 0; k < kRuns; ++k) {
    const ControllerConfig c = PaperFactorialConfig(k);
    RolloutWorkspace ws(c);
    Trajectory traj;
    const RolloutResult res = Simulate(c, scenario, &ws, &traj);
    PaperFactorialRun& run = r.runs[static_cast<size_t>(k)];
    run.levels = k;
    run.diverged = res.diverged();
    run.diverged_time = res.diverged_time;
    run.tracking_rmse = res.metrics.tracking_rmse;
    run.saturated_fraction = res.metrics.saturated_fraction;
    run.total_variation = res.metrics.total_variation;
    for (size_t i = 0; i < traj.rows.size(); i += 10) {
      const TrajectoryRow& row = traj.rows[i];
      run.t.push_back(row.t);
      run.error_norm.push_back(std::sqrt(row.e[0] * row.e[0] + row.e[1] * row.e[1] + row.e[2] * row.e[2]));
    }
  }
#ifndef T3TUNE_WITH_OPENMP
  (void)threads;
#endif
  return r;
}

int PaperFactorialResult::Diverged() const {
  int n = 0;
  for (const PaperFactorialRun& run : runs) n += run.diverged;
  return n;
}

int PaperFactorialResult::DivergedAt(int factor, int level) const {
  int n = 0;
  for (const PaperFactorialRun& run : runs) n += run.diverged && ((run.levels >> factor) & 1) == level;
  return n;
}

std::string PaperFactorialResult::FormatTable() const {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof(line), "%-4s %-5s %-7s %-6s %-11s %-8s | %-8s %-10s %-13s %-9s %s\n", "run", "zeta",
                "optimal", "delta", "anti_windup", "s/m", "status", "at [s]", "tracking_rmse", "saturated", "TV");
  out += line;
  for (const PaperFactorialRun& run : runs) {
    auto lv = [&](int f) { return (run.levels >> f) & 1; };
    std::snprintf(line, sizeof(line), "%-4d %-5s %-7s %-6s %-11s %-8s | %-8s %-10.3f %-13.4f %-9.3f %.4g\n",
                  run.levels, lv(0) ? "off" : "on", lv(1) ? "both" : "u1", lv(2) ? "1" : "0.001", lv(3) ? "on" : "off",
                  lv(4) ? "5/3" : "2", run.diverged ? "diverged" : "ok", run.diverged_time, run.tracking_rmse,
                  run.saturated_fraction, run.total_variation);
    out += line;
  }
  std::snprintf(line, sizeof(line), "%d of %zu diverged. Diverged runs per factor level (paper level / other):\n",
                Diverged(), runs.size());
  out += line;
  for (int f = 0; f < kPaperFactors; ++f) {
    std::snprintf(line, sizeof(line), "  %-12s %2d / %2d\n", kPaperFactorNames[f], DivergedAt(f, 0), DivergedAt(f, 1));
    out += line;
  }
  return out;
}

CsvTable PaperFactorialResult::ToCsv() const {
  CsvTable t;
  std::vector<std::vector<double>> factor(kPaperFactors);
  std::vector<double> levels, diverged, at, rmse, sat, tv;
  for (const PaperFactorialRun& run : runs) {
    levels.push_back(run.levels);
    for (int f = 0; f < kPaperFactors; ++f) factor[static_cast<size_t>(f)].push_back((run.levels >> f) & 1);
    diverged.push_back(run.diverged);
    at.push_back(run.diverged_time);
    rmse.push_back(run.tracking_rmse);
    sat.push_back(run.saturated_fraction);
    tv.push_back(run.total_variation);
  }
  t.AddColumn("run", levels);
  for (int f = 0; f < kPaperFactors; ++f) t.AddColumn(kPaperFactorNames[f], factor[static_cast<size_t>(f)]);
  t.AddColumn("diverged", diverged);
  t.AddColumn("diverged_time", at);
  t.AddColumn("tracking_rmse", rmse);
  t.AddColumn("saturated_fraction", sat);
  t.AddColumn("total_variation", tv);
  return t;
}

void PlotPaperFactorial(const PaperFactorialResult& r, const std::string& path) {
  // Two panels: the runs with delta = 0.001 (the paper's) and with delta = 1.
  std::vector<FigurePanel> panels;
  for (int dl = 0; dl < 2; ++dl) {
    FigurePanel p{std::string("paper preset factorial, |e(t)|, delta = ") + (dl ? "1" : "0.001") +
                      " (title: run number; z = zeta' off, b = u_op on both, w = anti-windup, s = s/m 5/3)",
                  "t [s]", "|e|", {}, true};
    for (const PaperFactorialRun& run : r.runs) {
      if (((run.levels >> 2) & 1) != dl) continue;
      std::string name = std::to_string(run.levels) + " ";
      if ((run.levels >> 0) & 1) name += "z";
      if ((run.levels >> 1) & 1) name += "b";
      if ((run.levels >> 3) & 1) name += "w";
      if ((run.levels >> 4) & 1) name += "s";
      name += run.diverged ? " (div)" : "";
      FigureSeries s{name, run.t, run.error_norm};
      s.dashed = run.diverged;
      p.series.push_back(std::move(s));
    }
    panels.push_back(std::move(p));
  }
  WritePngFigure(path, panels, 1100, 420);
}

}  // namespace t3tune
