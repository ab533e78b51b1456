// Figures from the CSVs the commands write (so `t3tune plot` can redraw any earlier run):
//   trajectory.csv (simulate)  -> errors.png (paper Fig. 6), inputs.png (Fig. 7: u1, u2, u_op),
//                                 sliding.png (Fig. 8: sigma1, sigma2, sigma3), estimate.png (Fhat vs truth)
//   history.csv (tune)         -> tuning_history.png
//   table2.csv (compare)       -> table2.png
// Several labelled runs (e.g. "default" and "tuned") are drawn in the same panels.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "t3tune/core/csv_table.hpp"

namespace t3tune {

struct LabelledTable {
  std::string label;
  std::string source;  // file name, for messages
  CsvTable table;
};

// Returns the PNG paths written.
std::vector<std::string> PlotTrajectories(const std::vector<LabelledTable>& runs, const std::string& out_dir);
std::string PlotTuningHistory(const LabelledTable& history, const std::string& out_dir);
std::string PlotTable2(const LabelledTable& table2, const std::string& out_dir);

}  // namespace t3tune
