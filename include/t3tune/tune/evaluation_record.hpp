// One evaluated candidate: where the optimiser asked (normalised u and the variables x), what every scenario
// returned, and the aggregated objective that went back to NLopt. The tuner's history, its checkpoint and its
// reports are lists of these.
#pragma once

#include <vector>

#include "t3tune/tune/tuning_problem.hpp"

namespace t3tune {

struct EvaluationRecord {
  int start = -1;                             // -1: the initial point; else the multi-start index
  int index_in_start = 0;                     // 0-based evaluation number within that start
  std::vector<double> u;                      // normalised point, as NLopt passed it
  std::vector<double> x;                      // decision variables, ToVariables(u)
  std::vector<ScenarioOutcome> outcomes;      // one per scenario, in scenario order
  std::vector<double> scenario_costs;         // PenalizedScenarioCost of each outcome
  double cost = 0.0;                          // the aggregate: always finite
  int num_diverged = 0;
};

}  // namespace t3tune
