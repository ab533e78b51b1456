// The tuning problem of a tuning spec: each scenario of the ensemble is one closed-loop rollout (sim/rollout.hpp)
// of the base controller with the decision variables' gains, priced by the objective's weights (RolloutCost of
// sim/metrics.hpp for finished rollouts; a diverged one is reported as such, with the fraction of the horizon it
// survived, and the tuner prices it, see tune/aggregate.hpp).
//
//   TuningSpec spec = ReadTuningSpec("tuning/paper.yaml");
//   RolloutProblem problem(spec);
//   TuneSummary summary;
//   Tune(spec.options, &problem, &summary);
//
// Scenario terms (TermNames): tracking_rmse, energy, estimation_rmse, peak_u, saturated_fraction,
// total_variation, final_error, diverged_time.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "t3tune/sim/rollout.hpp"
#include "t3tune/tune/tuning_problem.hpp"
#include "t3tune/tune/tuning_spec.hpp"

namespace t3tune {

class RolloutProblem : public TuningProblem {
 public:
  explicit RolloutProblem(const TuningSpec& spec);  // keeps a reference: `spec` must outlive the problem

  std::vector<TuningVariable> Variables() const override;
  int NumScenarios() const override { return static_cast<int>(spec_.scenarios.size()); }
  std::string ScenarioName(int scenario) const override { return spec_.scenarios[static_cast<size_t>(scenario)].name; }
  std::vector<std::string> TermNames() const override;
  void PrepareThreads(int num_threads) override;
  ScenarioOutcome EvaluateScenario(const std::vector<double>& x, int scenario, int thread) override;
  std::string Fingerprint() const override;

  // The member's controller with the decision variables set to x (what a rollout at x simulates).
  ControllerConfig ControllerAt(const std::vector<double>& x, int scenario) const;
  // The outcome of one finished or diverged rollout under the spec's weights (shared with re-simulation).
  static ScenarioOutcome Outcome(const RolloutResult& r, const Scenario& scenario, const CostWeights& weights);

 private:
  struct ThreadSlot {
    ControllerConfig config;                    // reused across rollouts: only the gains change
    std::unique_ptr<RolloutWorkspace> workspace;
  };
  const TuningSpec& spec_;
  std::vector<CostTermPtr> cost_terms_;  // the spec's weights, then its extra terms
  std::vector<ThreadSlot> slots_;
};

}  // namespace t3tune
