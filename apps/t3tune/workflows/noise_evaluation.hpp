// A controller under measurement noise on the case study, beside the best oracle (oracle_benchmark.hpp) at the
// same noise: for each intensity r [unit^2 s] (per-sample variance r / Ts) and `seeds` distinct noise seeds
// (measurement seed 2 + 7 k, k = 0 .. seeds - 1; seed k = 0 is the scenario's default, 2), one rollout of each
// controller and one of the oracle. Per row and controller: the mean tracking RMSE [0, 10] s and the mean total
// variation of u with their 95 % Student-t intervals, the mean saturated share, and the per-seed ratios to the
// oracle (RMSE_law / RMSE_oracle, TV_law / TV_oracle on the same seed: paired), each with its 95 % interval.
//
//   NoiseEvaluation e = EvaluateMeasurementNoise({{"hold_manifold", config}}, {0.0, 1e-6, 1e-4}, 20, 2);
//   std::puts(e.FormatTable().c_str());
//   e.rows[2].controllers[0].rmse_ratio.upper() <= 1.1   // within 10 % of the oracle, at 95 %
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "t3tune/control/controller_config.hpp"
#include "workflows/paired_statistics.hpp"

namespace t3tune {

struct NoiseCell {
  std::vector<double> rmse, tv;     // per seed
  MeanInterval rmse_mean, tv_mean;
  MeanInterval rmse_ratio, tv_ratio;  // per-seed ratios to the oracle (the oracle's own cell: 1)
  double saturated = 0.0;           // mean saturated share of the horizon
  int diverged = 0;
};

struct NoiseRow {
  double intensity = 0.0;             // r [unit^2 s]
  std::vector<NoiseCell> controllers; // in the order given
  NoiseCell oracle;
};

struct NoiseEvaluation {
  int seeds = 0;
  std::vector<std::string> names;
  std::vector<NoiseRow> rows;
  std::string FormatTable() const;  // a Markdown table, one line per (intensity, controller)
};

NoiseEvaluation EvaluateMeasurementNoise(const std::vector<std::pair<std::string, ControllerConfig>>& controllers,
                                         const std::vector<double>& intensities, int seeds, int threads);

}  // namespace t3tune
