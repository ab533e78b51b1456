// Sensitivity of the two tracking targets (the `default` preset, which aims at e = 0, and the `hold_manifold`
// preset) to the sampling period, the initial error, the plant and the estimator's MF count, on paired seeds.
//
// Cells (each changes one thing of the case study): base; Ts = 5 ms; Ts = 10 ms (the integrator step stays 1 ms);
// e(0) = 0.5 x and 2 x [1, 0, 1]; the built-in plant `mild` (F = sin z1 + 0.5 z2^2 - 0.3 z1 z2 + 0.5 tanh z3,
// d of the case study); estimator grids of 3 x 3 and 7 x 7 MFs (T3, inputs e1, e3 on [-2, 2]). Seed k moves
// e(0) by a normal draw of std 0.1 per component (the same draw for both controllers: paired). Per cell: mean
// tracking RMSE [0, 10] s with its 95 % interval for each controller, the paired Wilcoxon signed-rank test of
// hold_manifold against default, and the mean total variation of u.
//
//   ControllerSensitivity r = RunControllerSensitivity(20, 2);   // seeds, threads
//   std::puts(r.FormatTable().c_str());
#pragma once

#include <string>
#include <vector>

#include "workflows/paired_statistics.hpp"

namespace t3tune {

struct SensitivityCell {
  std::string name;                     // "base", "Ts = 5 ms", ...
  std::vector<double> default_rmse, hold_rmse;  // per seed
  MeanInterval default_mean, hold_mean;
  double default_tv = 0.0, hold_tv = 0.0;  // mean total variation of u
  WilcoxonResult test;                  // hold_manifold vs default
  int diverged = 0;                     // rollouts of either controller that diverged
};

struct ControllerSensitivity {
  int seeds = 0;
  std::vector<SensitivityCell> cells;
  std::string FormatTable() const;  // a Markdown table
};

ControllerSensitivity RunControllerSensitivity(int seeds, int threads);

}  // namespace t3tune
