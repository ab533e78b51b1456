#include "t3tune/sim/cost_term.hpp"

#include <algorithm>

#include "t3tune/sim/rollout.hpp"

namespace t3tune {

double WeightedMetricsCost::Value(const RolloutResult& r, const Scenario& scenario) const {
  return RolloutCost(r.metrics, false, scenario.t_final, scenario.t_final, weights_);
}

double TotalCost(const std::vector<CostTermPtr>& terms, const RolloutResult& r, const Scenario& scenario,
                 double max_finite_cost) {
  double sum = 0.0;
  for (const CostTermPtr& term : terms) sum += term->Value(r, scenario);
  return std::min(sum, max_finite_cost);
}

}  // namespace t3tune
