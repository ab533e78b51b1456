#include "t3tune/tune/aggregate.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "t3tune/sim/metrics.hpp"

namespace t3tune {

double PenalizedScenarioCost(const ScenarioOutcome& outcome, double penalty) {
  if (!outcome.diverged && std::isfinite(outcome.cost)) return std::min(outcome.cost, penalty);
  return DivergedCost(penalty, outcome.progress);
}

double AggregateCosts(const std::vector<double>& costs, TuneAggregate aggregate, double quantile) {
  if (costs.empty()) throw std::invalid_argument("AggregateCosts: no costs");
  if (aggregate == TuneAggregate::kMean) {
    double sum = 0.0;
    for (double c : costs) sum += c;  // scenario order: the same sum for any thread count
    return sum / static_cast<double>(costs.size());
  }
  std::vector<double> sorted = costs;
  std::sort(sorted.begin(), sorted.end());
  const double h = quantile * static_cast<double>(sorted.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(h));
  if (lo + 1 >= sorted.size()) return sorted.back();
  const double frac = h - static_cast<double>(lo);
  return sorted[lo] + frac * (sorted[lo + 1] - sorted[lo]);
}

}  // namespace t3tune
