// Private to the simulator: F(zd) along a reference that follows the plant (the case study, zd3' = F(zd) +
// zd2 ud1), recorded once per scenario for the fixed-step RK4 rollout.
//
// The reference's own states do not depend on the controller or the error, so every RK4 rollout of one scenario
// evaluates F at the same zd, at each sample and at each stage. The tape integrates the reference states alone
// with the same RK4 operations (Rk4StepUpTo: components do not mix, so they get the bits the coupled
// integration gives them) and keeps F at every point, so a rollout that reads the tape has the bits of one
// that evaluates F live, and a model plant evaluates F only at z (tuning rolls a scenario out hundreds of times).
// Each value also keeps whether the plant reported it outside its range (model_extrapolation), so the
// statistic counts the evaluations the tape stood in for, exactly as if they had been made.
#pragma once

#include <cstdint>
#include <vector>

#include "t3tune/dynamics/plant.hpp"
#include "t3tune/dynamics/reference.hpp"
#include "t3tune/sim/scenario.hpp"

namespace t3tune {

class ReferenceTape {
 public:
  // Tapes above this many values (about 16 MB) are not built: the rollout evaluates F live (very long horizons,
  // where memory must stay independent of T).
  static constexpr long kMaxValues = 2000000;
  // Whether a tape applies: a reference that follows the plant, the RK4 integrator, and a bounded size.
  static bool Applies(const Scenario& scenario);

  // Evaluates F on `plant` (this thread's copy) along the scenario's reference; leaves its statistics reset.
  ReferenceTape(const Scenario& scenario, const UnknownDynamics& plant);

  // Whether this tape was recorded for the scenario's plant, reference and time grid.
  bool Matches(const Scenario& scenario) const;

  // F(zd) at sample k, and at right-hand-side evaluation j of the rollout (its RK4 stages in order); each read
  // counts as one evaluation of the plant (UseCounts).
  double AtSample(int k) { return Use(static_cast<size_t>(k)); }
  double AtStage(long j) { return Use(static_cast<size_t>(num_samples_) + static_cast<size_t>(j)); }

  void ResetCounts() { used_ = outside_used_ = 0; }
  long used() const { return used_; }
  long outside_used() const { return outside_used_; }

 private:
  double Use(size_t i) {
    ++used_;
    outside_used_ += outside_[i];
    return values_[i];
  }
  PlantPtr plant_;          // held, so that the addresses compared by Matches cannot be reused
  ReferencePtr reference_;
  double ts_ = 0.0;
  int substeps_ = 0, num_steps_ = 0, num_samples_ = 0;
  std::vector<double> values_;   // samples 0..n, then the stages of every step
  std::vector<uint8_t> outside_;
  long used_ = 0, outside_used_ = 0;
};

}  // namespace t3tune
