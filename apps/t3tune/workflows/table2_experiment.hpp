// The paper's Table 2 experiment in closed loop: T1, T2 and T3 estimators inside the same controller, process
// noise ("we add a noise to the dynamics") at several variances, several seeds each. For every cell the
// estimation RMSE (docs/definitions.md#metrics: the FLS estimate against the clean truth F(z) - F(zd) + d) and the
// tracking RMSE, as mean and standard deviation over the seeds.
//
//   Table2Options o;                         // T1/T2/T3 x {0, 0.05, 0.1} x 10 seeds, default preset
//   Table2Result r = RunTable2Experiment(o);
//   std::puts(r.FormatTable().c_str());
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "t3tune/control/controller_config.hpp"
#include "t3tune/fuzzy/fls_model.hpp"
#include "t3tune/core/csv_table.hpp"
#include "t3tune/sim/scenario.hpp"

namespace t3tune {

struct Table2Options {
  std::vector<FlsType> types = {FlsType::kT1, FlsType::kT2, FlsType::kT3};
  std::vector<double> variances = {0.0, 0.05, 0.1};
  int seeds = 10;
  std::uint64_t first_seed = 1;
  ControllerConfig controller = MakeControllerConfig(ControllerPreset::kDefault);  // estimator type replaced per cell
  Scenario scenario;  // the case study; noise variance and seeds replaced per rollout
  int threads = 0;    // 0: OpenMP default
  bool IsValid(std::string* why) const;
};

struct Table2Cell {
  FlsType type;
  double variance;
  double estimation_mean, estimation_std, tracking_mean, tracking_std;
  int diverged;  // rollouts that diverged (their metrics still count, over the samples before it)
  std::vector<double> estimation, tracking;  // per seed
};

struct Table2Result {
  std::vector<Table2Cell> cells;  // types outer, variances inner
  double wall_seconds = 0.0;
  int rollouts = 0;
  std::string FormatTable() const;  // side by side with the paper's values
  CsvTable ToCsv() const;           // one row per cell
  nlohmann::json ToJson() const;
};

// The paper's Table 2 value for (type, variance), or a negative number when the paper has none.
double PaperTable2Rmse(FlsType type, double variance);

Table2Result RunTable2Experiment(const Table2Options& options);

}  // namespace t3tune
