// The price of one finished rollout, as a sum of terms. Today's objective (w_rmse * RMSE + w_energy * energy +
// penalties, capped; sim/metrics.hpp) is one implementation, WeightedMetricsCost; a library user adds their own
// (e.g. a lateral-error or a final-pose term) by deriving from CostTerm and appending it to the tuning spec's
// `extra_cost_terms`. Terms are const and shared between threads; a diverged rollout is priced by the tuner
// (tune/aggregate.hpp), not by the terms.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "t3tune/sim/metrics.hpp"
#include "t3tune/sim/scenario.hpp"

namespace t3tune {

struct RolloutResult;

class CostTerm {
 public:
  virtual ~CostTerm() = default;
  virtual std::string Name() const = 0;
  // A finite, non-negative price of a rollout that finished (r.status == ok).
  virtual double Value(const RolloutResult& r, const Scenario& scenario) const = 0;
};

using CostTermPtr = std::shared_ptr<const CostTerm>;

class WeightedMetricsCost final : public CostTerm {
 public:
  explicit WeightedMetricsCost(const CostWeights& weights) : weights_(weights) {}
  std::string Name() const override { return "weighted_metrics"; }
  double Value(const RolloutResult& r, const Scenario& scenario) const override;
  const CostWeights& weights() const { return weights_; }

 private:
  CostWeights weights_;
};

// The sum of the terms, capped at `max_finite_cost` like every finite cost.
double TotalCost(const std::vector<CostTermPtr>& terms, const RolloutResult& r, const Scenario& scenario,
                 double max_finite_cost);

}  // namespace t3tune
