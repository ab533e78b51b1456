// The main job (`t3tune run`, the README's first command): the whole mission on the paper's case study.
//
//   1. identification table: T1, T2, T3 fitted to the committed case-study logs (datasets/, F + d frame) at
//      noise variances 0 / 0.05 / 0.1, validation RMSE against F_true beside the paper's Table 2;
//   2. a robot log: a closed-loop run of the default controller with process noise, logged with measurement
//      noise (what a real robot records), and a T3 model of Delta = F(z) - F(zd) + d identified from it in
//      error coordinates (inputs e1, e3: the controller's estimator);
//   3. the plant's F + d identified from the robot's committed open-loop log (datasets/case_study_var0.05.csv)
//      by cross-validated selection (PlantSelectionOptions), optionally a bootstrap ensemble of it;
//   4. tuning on the identified model: the default spec (tuning/paper.yaml) with every scenario's plant
//      replaced by the model (SpecOnPlants) and the estimator seeded by step 2, a reduced budget; the true F
//      is never simulated by the tuner;
//   5. validation: the default and the tuned gains on the spec's scenarios with the model and with the TRUE
//      plant, side by side (cost, tracking, the gap); with an ensemble, the gains tuned over it as well;
//   6. export: the versioned parameter file and the generated C of the tuned controller;
//   7. the case study simulated with the default and the tuned controller, the Table 2 experiment, and plots.
//
//   MainJobOptions o;  o.out_dir = "runs/case-study";
//   MainJobReport r = RunMainJob(o);      // prints progress on stderr; returns what it wrote
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "t3tune/dynamics/plant.hpp"
#include "t3tune/fuzzy/fls_model.hpp"
#include "t3tune/ident/model_selection.hpp"
#include "t3tune/tune/tuning_spec.hpp"
#include "workflows/data_driven_guard.hpp"

namespace t3tune {

struct MainJobOptions {
  std::string out_dir = "runs/case-study";
  std::string spec_path;       // empty: <source>/tuning/paper.yaml
  std::string datasets_dir;    // empty: <source>/datasets
  int tune_evaluations = 150;  // the tuner's budget (the spec's own is 400)
  int compare_seeds = 20;
  int ensemble_models = 0;     // > 0: also tune over a bootstrap ensemble of that many plant models
  double ensemble_quantile = 0.9;  // the ensemble tuning's aggregate: this quantile of the member x scenario costs
  int guard_models = 3;        // bootstrap models held out for the guard (data_driven_guard.hpp)
  int guard_candidates = 1000; // the guard tries the tuner's evaluations best first, up to this many
  int threads = 0;             // 0: all cores
  std::uint64_t seed = 1;
  bool identification_table = true;
  bool plots = true;
  bool IsValid(std::string* why) const;
};

// One parameter set on one side (the identified model or the true plant) of the spec's scenarios.
struct MainJobSide {
  double cost = 0.0;           // the spec's objective: its aggregate of the penalised scenario costs
  double tracking_rmse = 0.0;  // mean over the finished scenarios
  int diverged = 0;
};

struct MainJobReport {
  std::string text;                    // the printed report
  std::vector<std::string> artefacts;  // every file written
  std::string plant_model_name;        // the selection's choice, e.g. "t2 3mf reg=0.01 equation"
  double plant_model_seconds = 0.0;    // the selection's wall time
  MainJobSide default_model, tuned_model, default_truth, tuned_truth;
  std::vector<FlsModel> ensemble;      // the bootstrap models tuned over (ensemble_models > 0)
  std::vector<FlsModel> held_out;      // the bootstrap models the guard validates on (guard_models)
  GuardResult guard;                   // the single-model tuning's guard: the tuned gains are guard.x
  MainJobSide unguarded_truth;         // the tuner's best on the true plant (= tuned_truth when accepted at rank 0)
  GuardResult ensemble_guard;
  MainJobSide ensemble_model, ensemble_truth;  // gains tuned over the ensemble: on it, and on the truth
  double default_cost = 0.0, tuned_cost = 0.0;  // on the true plant (= default_truth.cost, tuned_truth.cost)
  double default_tracking_rmse = 0.0, tuned_tracking_rmse = 0.0;
  double default_energy = 0.0, tuned_energy = 0.0;
};

MainJobReport RunMainJob(const MainJobOptions& options);

// The selection grid step 3 identifies F + d with: the case study's inputs (z1, z2, z3, t) and fit settings,
// types t1, t2, t3 x 2, 3 MFs per input x regularisations 1e-8, 1e-4, 1e-2, 5 folds, seed 1.
SelectionOptions PlantSelectionOptions(int threads);
// The spec's scenarios on each of `plants` (only the plant replaced), plant-major; names "model_K/NAME" when
// there are several plants.
TuningSpec SpecOnPlants(const TuningSpec& spec, const std::vector<PlantPtr>& plants);
// The spec's objective and mean tracking RMSE at x (the tuner's variables), its scenarios on `threads`.
MainJobSide EvaluateSpec(const TuningSpec& spec, const std::vector<double>& x, int threads);

}  // namespace t3tune
