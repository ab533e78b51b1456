// Does cross-validated selection choose well on robots it was not tuned on? For each synthetic robot
// (dataset_generator.hpp: smooth, with a saturation, with a product term) and data seed: a log of that
// robot, SelectModel on it, then EVERY candidate refitted on the whole log (CandidateOptions, as the chosen
// one is) and scored on the yardstick, data the selection never saw from the same generator: a fresh log
// (seed + 1000, `fresh_experiments` experiments, ~10 000 samples by default), RMSE against F_true (no
// measurement noise in the yardstick, unlike the target y whose noise floor compresses every ratio
// towards 1; the RMSE vs y is reported too). The choice's ratio: its yardstick RMSE over the lowest of all
// candidates tried. The yardstick's own sampling spread: the same ratios on a second fresh log (seed + 2000). Also the nesting contract on every refit: training RMSE
// T3 <= T2 <= T1 along its stages, no stage worse on the validation blocks than its start.
//
//   SelectionStudyOptions o;              // 3 robots x seeds 1-5, 120 experiments each, selection's defaults
//   for (const SelectionStudyRow& r : RunSelectionStudy(o)) std::puts(r.Format().c_str());
//
// Used by tests/ident_selection_test.cpp (a small grid) and bench/ident_bench.cpp (`--selection-study`).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "t3tune/ident/model_selection.hpp"

namespace t3tune {

struct SelectionStudyOptions {
  std::vector<std::string> robots = {"smooth", "saturation", "product"};
  std::vector<std::uint64_t> seeds = {1, 2, 3, 4, 5};
  int num_experiments = 120;              // of 0.5 s each (about 50 samples each)
  int fresh_experiments = 200;            // of each yardstick log
  double process_noise_variance = 0.01;   // measurement noise: the generator's default (std 0.01)
  SelectionOptions selection;             // grid, folds, rule; base.inputs z1, z2, z3
};

struct SelectionStudyRow {
  std::string robot;
  std::uint64_t seed = 0;
  int num_samples = 0;
  std::vector<CandidateResult> table;     // SelectModel's candidates (cross-validation numbers)
  int chosen = -1;                        // SelectModel's choice (index into table)
  // Per candidate (+inf when not evaluated): the refit's RMSE vs y on the fresh and the second fresh log,
  // and vs F_true on both.
  std::vector<double> fresh_rmse, second_rmse, truth_rmse, second_truth_rmse;
  // The RMSE of candidate `index` (default: the choice) over the best candidate's: vs F_true (Ratio, the
  // yardstick) and vs y, on the fresh and on the second fresh log.
  double Ratio(int index = -1) const;
  double SecondRatio(int index = -1) const;
  double TargetRatio(int index = -1) const;
  double SecondTargetRatio(int index = -1) const;
  // Nesting over every refit: the largest relative training increase from one stage to the next (<= 0 when
  // T3 <= T2 <= T1 holds; the embedding keeps the output to ~1e-15), and the number of stages that returned
  // a model worse on the validation blocks than their start (0 when the keep-the-better rule holds).
  double worst_stage_train_increase = 0.0;
  int stages_worse_than_start = 0;
  int refits = 0;
  bool chosen_is_final_fit = false;       // the chosen candidate's refit is SelectModel's model, same bytes
  std::string Format() const;
};

// The same on given data: SelectModel on `log`, every candidate refitted on it and scored on `fresh` and
// `second` (prepared with the selection's inputs; the F_true columns are needed).
SelectionStudyRow ScoreSelection(const IdentData& log, const IdentData& fresh, const IdentData& second,
                                 const SelectionOptions& selection);
SelectionStudyRow RunSelectionStudyOne(const std::string& robot, std::uint64_t seed, const SelectionStudyOptions& o);
std::vector<SelectionStudyRow> RunSelectionStudy(const SelectionStudyOptions& o);

}  // namespace t3tune
