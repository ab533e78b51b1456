// Does cross-validated selection choose well on robots it was not tuned on? For each synthetic robot
// (dataset_generator.hpp: smooth, with a saturation, with a product term) and data seed: a log of that
// robot, SelectModel on it, then EVERY candidate refitted on the whole log (CandidateOptions, as the chosen
// one is) and scored against F_true on a fresh log of the same robot (seed + 1000): the chosen candidate's
// fresh RMSE over the best fresh RMSE of all candidates tried; and likewise on the refits' validation
// blocks (against y; blocks no refit trained on). Also the nesting contract on every refit:
// training RMSE T3 <= T2 <= T1 along its stages, and no stage worse on the validation blocks than its start.
//
//   SelectionStudyOptions o;              // 3 robots x seeds 1-5, 40 experiments each, selection's defaults
//   for (const SelectionStudyRow& r : RunSelectionStudy(o)) std::puts(r.Format().c_str());
//
// Used by tests/ident_selection_test.cpp (a small grid and short logs) and bench/ident_bench.cpp
// (`--selection-study`, the full grid on longer logs).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "t3tune/ident/model_selection.hpp"

namespace t3tune {

struct SelectionStudyOptions {
  std::vector<std::string> robots = {"smooth", "saturation", "product"};
  std::vector<std::uint64_t> seeds = {1, 2, 3, 4, 5};
  int num_experiments = 40;               // of 0.5 s each (about 50 samples each)
  double process_noise_variance = 0.01;   // measurement noise: the generator's default (std 0.01)
  SelectionOptions selection;             // grid, folds, iterations; base.inputs z1, z2, z3
};

struct SelectionStudyRow {
  std::string robot;
  std::uint64_t seed = 0;
  int num_samples = 0;
  std::string chosen, best;               // candidate names
  double chosen_cv_rmse = 0.0;            // the selection's cross-validation RMSE of its choice
  double chosen_fresh_rmse = 0.0, best_fresh_rmse = 0.0;  // vs F_true on the fresh log
  double Ratio() const { return chosen_fresh_rmse / best_fresh_rmse; }
  // The same on the refits' own validation blocks (IdentifyOptions::split, held out of every refit): the
  // chosen candidate's RMSE vs y there over the lowest of all candidates.
  std::string best_on_validation;
  double chosen_validation_rmse = 0.0, best_validation_rmse = 0.0;
  double ValidationRatio() const { return chosen_validation_rmse / best_validation_rmse; }
  // Nesting over every refit: the largest relative training increase from one stage to the next (<= 0 when
  // T3 <= T2 <= T1 holds; the embedding keeps the output to ~1e-15), and the number of stages that returned
  // a model worse on the validation blocks than their start (0 when the keep-the-better rule holds).
  double worst_stage_train_increase = 0.0;
  int stages_worse_than_start = 0;
  int refits = 0;
  std::string Format() const;
};

SelectionStudyRow RunSelectionStudyOne(const std::string& robot, std::uint64_t seed, const SelectionStudyOptions& o);
std::vector<SelectionStudyRow> RunSelectionStudy(const SelectionStudyOptions& o);

}  // namespace t3tune
