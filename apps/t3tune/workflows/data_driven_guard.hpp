// The guard of the data-driven flow: tuned gains are accepted only if they beat the default gains on plants
// the tuner never saw, built from the log alone (never from the true F). A model identified from a log is only
// known inside the region the log covers; beyond it the model plant holds its edge value (the evaluator clamps
// its inputs), and an optimiser tuning on it can exploit that flat edge: gains that ignore a mode the data
// cannot show, cheap on the model, unstable on the robot. The guard's validation plants are therefore
//   - held-out models: the same candidate refitted on bootstrap resamples of the log's blocks (another draw
//     of the identification's error), each with the model's clamped edges; and
//   - the tuned model continued beyond its region by its edge slope (EdgeSlopePlant): a second, equally
//     plausible reading of "what lies outside the data", which keeps the gradient instead of flattening it.
// A candidate (the tuner's evaluations in order of their cost on the tuning model) is accepted when, on every
// validation plant, its cost (the spec's objective over the spec's scenarios) is below the defaults'; the first
// accepted one is returned, else the default gains (a fallback the report names). So the flow never returns
// gains that the data's own plausible plants say are worse than the defaults.
//
//   GuardResult g = GuardTunedGains(spec, ValidationPlants(model, held_out), tune, GuardOptions{}, threads);
//   g.x: the gains to use; g.accepted: false = the defaults (fallback)
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "t3tune/dynamics/model_plant.hpp"
#include "t3tune/dynamics/plant.hpp"
#include "t3tune/fuzzy/fls_model.hpp"
#include "t3tune/tune/tuner.hpp"
#include "t3tune/tune/tuning_spec.hpp"

namespace t3tune {

// F + d of an identified model inside its region (the centre range of each input) and, outside it, the value
// at the nearest point of the region plus the model's slope over its last interval of centres there:
//   F(v) = M(c) + sum_i g_i (v_i - c_i),   c = clamp(v),   g_i = (M(c) - M(c - h_i e_i)) / h_i
// with h_i = the edge centre minus its neighbour (signed: positive at the upper edge). The secant spans a whole
// MF interval because near an edge centre only the edge MF may fire (a constant-consequent model is flat
// there). Time is clamped only (not a state). Inside the region: the model plant's value, bit for bit.
class EdgeSlopePlant final : public UnknownDynamics {
 public:
  EdgeSlopePlant(const FlsModel& model, std::string source);
  double F(const double* z, double t, const double* u) const override;
  double D(double, const double*) const override { return 0.0; }
  std::unique_ptr<UnknownDynamics> Clone() const override;
  nlohmann::json Describe() const override;

 private:
  EdgeSlopePlant(const EdgeSlopePlant& other);
  double At(const double* v, const double* u) const;  // the clamped model at inputs v (z1, z2, z3, t)
  std::unique_ptr<ModelPlant> model_;
  std::string source_;
  std::vector<int> input_index_;  // per model input: 0..2 = z1..z3, 3 = t
  std::vector<double> lo_, hi_;
  std::vector<double> lo_step_, hi_step_;  // the last interval of centres at each edge
};

struct GuardOptions {
  int candidates = 8;  // the tuner's best evaluations tried, in order of their cost on the tuning model (the main
                       // job tries its whole history: MainJobOptions::guard_candidates)
  bool IsValid(std::string* why) const;
};

struct GuardPlantCosts {
  std::string plant;         // e.g. "held-out bootstrap model 2", "edge-slope continuation"
  double default_cost = 0.0;
  double chosen_cost = 0.0;  // of the returned gains (= default_cost on a fallback)
};

struct GuardResult {
  bool accepted = false;     // false: no candidate passed, the defaults are returned
  int evaluation = 0;        // the returned point's index in the tuner's history (0 = the defaults)
  int rank = -1;             // its rank by cost on the tuning model (0 = the tuner's best); -1 on a fallback
  int tried = 0;             // candidates checked
  std::vector<double> x;     // the returned gains (the tuner's variables)
  std::vector<GuardPlantCosts> plants;
  std::string Summary() const;  // one line for the report
};

// The validation plants: `model` continued by its edge slope, then each held-out model as a model plant
// (clamped edges).
std::vector<std::pair<std::string, PlantPtr>> GuardPlants(const FlsModel& model, const std::vector<FlsModel>& held_out);

// `spec`: the tuning spec (its scenarios' plants are replaced by each validation plant in turn).
GuardResult GuardTunedGains(const TuningSpec& spec, const std::vector<std::pair<std::string, PlantPtr>>& plants,
                            const TuneSummary& tune, const GuardOptions& options, int threads);

}  // namespace t3tune
