// The abstract problem the tuner optimises: decision variables with bounds, and an ensemble of scenarios whose
// outcomes (a cost and whether the rollout diverged) the tuner aggregates into one objective per candidate.
//
// The tuner knows nothing about simulators. A problem only has to answer "what does scenario s cost at x?",
// deterministically and thread-safely for distinct `thread` indices (one workspace per thread):
//
//   class MyProblem : public TuningProblem {
//     std::vector<TuningVariable> Variables() const override { return {{"k", 0.1, 10.0, 1.0, true}}; }
//     int NumScenarios() const override { return 4; }
//     void PrepareThreads(int n) override { workspaces_.resize(n); }
//     ScenarioOutcome EvaluateScenario(const std::vector<double>& x, int s, int thread) override {
//       return Rollout(x, s, &workspaces_[thread]);     // touches only workspaces_[thread]
//     }
//   };
//
// Common mistakes: keeping per-call state in members other than the per-thread workspace (data race); letting
// the outcome depend on the thread index or on the order scenarios are evaluated (breaks "any thread count gives
// identical bytes"); reporting NaN as a cost instead of setting `diverged` (the tuner copes, but says less).
#pragma once

#include <string>
#include <vector>

namespace t3tune {

// One decision variable. The optimiser works in a normalised coordinate u in [0, 1]:
// x = lower + u * (upper - lower), or geometrically between the bounds when `log_scale` (for a gain that spans
// decades; needs 0 < lower).
struct TuningVariable {
  std::string name;
  double lower = 0.0;    // lower bound, the variable's own unit
  double upper = 1.0;    // upper bound, > lower
  double initial = 0.5;  // start point of the first start, inside [lower, upper]
  bool log_scale = false;
};

// The result of one rollout. `cost` is read only when !diverged; a non-finite cost counts as diverged.
struct ScenarioOutcome {
  double cost = 0.0;
  bool diverged = false;
  double progress = 0.0;      // fraction of the horizon completed when it diverged, in [0, 1]; shapes the penalty
  std::vector<double> terms;  // named by TuningProblem::TermNames() (e.g. rmse, energy); may be non-finite
};

class TuningProblem {
 public:
  virtual ~TuningProblem() = default;

  virtual std::vector<TuningVariable> Variables() const = 0;
  virtual int NumScenarios() const = 0;
  virtual std::string ScenarioName(int scenario) const { return "s" + std::to_string(scenario); }
  virtual std::vector<std::string> TermNames() const { return {}; }

  // Called once before any evaluation with the number of threads that will call EvaluateScenario; thread
  // indices are then 0 .. num_threads - 1.
  virtual void PrepareThreads(int num_threads) { (void)num_threads; }

  // Must be deterministic in (x, scenario) and safe to call concurrently for distinct `thread` values.
  virtual ScenarioOutcome EvaluateScenario(const std::vector<double>& x, int scenario, int thread) = 0;

  // Identifies the problem's definition (e.g. the spec and config text) so a checkpoint is never resumed
  // against a different problem. Empty means "no check beyond variables and options".
  virtual std::string Fingerprint() const { return ""; }
};

}  // namespace t3tune
