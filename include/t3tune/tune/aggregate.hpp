// How one candidate's scenario costs become its objective, and how a diverged rollout is priced.
//
// Per scenario (PenalizedScenarioCost): a finite cost c counts as min(c, penalty); a diverged rollout (or a
// non-finite cost) counts as penalty * (2 - 0.5 * progress), i.e. in [1.5, 2] * penalty, so it is finite,
// strictly above every finite cost, and a rollout that survives longer is preferred (a slope for the
// optimiser out of the diverged region). No NaN ever leaves these functions.
//
// Over scenarios (AggregateCosts): the mean, summed in scenario order, or a quantile (linear interpolation
// between order statistics, as R's type 7 / numpy's default), e.g. 0.9 for robust tuning, 1 for the worst case.
#pragma once

#include <string>
#include <vector>

#include "t3tune/core/enum_names.hpp"
#include "t3tune/tune/tuning_problem.hpp"

namespace t3tune {

enum class TuneAggregate { kMean, kQuantile };
inline constexpr EnumName<TuneAggregate> kTuneAggregateNames[] = {
    {TuneAggregate::kMean, "mean"}, {TuneAggregate::kQuantile, "quantile"}};
T3TUNE_ENUM_FUNCTIONS(TuneAggregate, kTuneAggregateNames)

// `penalty` must be finite and > 0.
double PenalizedScenarioCost(const ScenarioOutcome& outcome, double penalty);

// `costs` must be non-empty and finite; `quantile` in [0, 1] (read only for kQuantile).
double AggregateCosts(const std::vector<double>& costs, TuneAggregate aggregate, double quantile);

}  // namespace t3tune
