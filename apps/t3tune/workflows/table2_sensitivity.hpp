// The fair Table 2 experiment (table2_experiment.hpp) repeated per sensitivity cell: each cell changes one thing
// of the case study and re-runs RunTable2Experiment as it is (each type identified on its own from the cell's
// log with the cell's identification options, common gains, paired seeds, Wilcoxon tests of T2 vs T1 and T3 vs
// T2) on a reduced budget.
//
// Cells: base; 3 x 3 and 7 x 7 MFs (the identification's grid); Ts = 5 ms and 10 ms (controller and sampling; the
// integrator step stays 1 ms; the log is the case study's, sampled at 1 ms); e(0) = 0.5 x and 2 x [1, 0, 1]; the
// built-in plant `mild` (F = sin z1 + 0.5 z2^2 - 0.3 z1 z2 + 0.5 tanh z3, d of the case study), whose log is the
// same closed-loop run on that plant (ClosedLoopIdentLog(seed, mild)).
//
//   Table2SensitivityOptions o;          // 10 seeds, process 0 and 1e-2, measurement 1e-6
//   Table2Sensitivity r = RunTable2Sensitivity(o);
//   std::puts(r.FormatTable().c_str());
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "workflows/table2_experiment.hpp"

namespace t3tune {

struct Table2SensitivityOptions {
  Table2Options base = ReducedBudget();  // the cells' common options (its gains must be common only)
  std::uint64_t log_seed = 1;            // ClosedLoopIdentLog's seed, for every cell's log
  std::vector<std::string> cells;        // names from Table2SensitivityCellNames(); empty: all
  double significance = 0.05;            // a ranking is claimed where the paired test's p is below it
  bool IsValid(std::string* why) const;
  // 10 seeds, process intensities {0, 1e-2} [unit^2/s], measurement {1e-6} [unit^2 s], common gains.
  static Table2Options ReducedBudget();
};

struct Table2SensitivityCell {
  std::string name;
  Table2Result result;
};

struct Table2Sensitivity {
  double significance = 0.05;
  std::vector<Table2SensitivityCell> cells;
  double wall_seconds = 0.0;
  // A Markdown table: per cell and noise intensity the estimation RMSE of each type (mean +- 95 % interval),
  // the p-values of T2 vs T1 and T3 vs T2, and the ranking claimed (only the significant pairs).
  std::string FormatTable() const;
  nlohmann::json ToJson() const;  // per cell: the name and Table2Result::ToJson()
  const Table2SensitivityCell* Find(const std::string& name) const;
};

// "base", "3 x 3 MFs", "7 x 7 MFs", "Ts = 5 ms", "Ts = 10 ms", "e(0) x 0.5", "e(0) x 2", "plant mild".
std::vector<std::string> Table2SensitivityCellNames();

// The ranking of `later` against `earlier` (types adjacent in Table2Options::types) on the estimation RMSE:
// "T2 < T1" / "T2 > T1" where the paired test is significant, "T2 ~ T1" where it is not.
std::string Table2RankingClaim(const Table2Cell& earlier, const Table2Cell& later, double significance);

// Throws InputError for invalid options or an unknown cell name (before any work).
Table2Sensitivity RunTable2Sensitivity(const Table2SensitivityOptions& options);

}  // namespace t3tune
