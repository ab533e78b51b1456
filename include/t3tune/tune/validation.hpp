// Monte-Carlo validation of one parameter set: every scenario of a (generated) ensemble simulated once with the
// same gains, then summarised: quantiles of tracking RMSE and energy over the finished rollouts, the diverged
// rate with a 95 % Wilson score interval, and the worst scenarios by cost. `t3tune validate` writes:
//   scenarios.csv  one row per scenario, in scenario order: scenario (index), diverged (0/1), cost (the spec's
//                  objective, a diverged rollout priced as in tuning), progress, then every term
//                  (tracking_rmse, energy, ...; empty when not finite)
//   summary.json   the result (same bytes for any threads x MPI ranks layout), see ValidationSummaryJson
//   session.json   processes, threads_per_process, rollouts, seconds, rollouts_per_second, bytes exchanged
//   histogram.png  the distribution of tracking RMSE over the finished rollouts
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "t3tune/core/csv_table.hpp"
#include "t3tune/tune/tuning_problem.hpp"
#include "t3tune/tune/tuning_spec.hpp"

namespace t3tune {

constexpr const char* kValidationFormat = "t3tune-validation/1";

// A binomial rate k / n with its Wilson score interval at normal quantile z (1.96 for 95 %):
// centre (p + z^2/2n) / (1 + z^2/n), half-width z / (1 + z^2/n) * sqrt(p (1 - p) / n + z^2 / 4n^2).
struct RateInterval {
  double rate = 0.0, lower = 0.0, upper = 0.0;
};
RateInterval WilsonInterval(long long failures, long long trials, double z = 1.959963984540054);

struct ValidationResult {
  std::vector<std::string> scenario_names;
  std::vector<std::string> term_names;
  std::vector<ScenarioOutcome> outcomes;  // in scenario order
  std::vector<double> costs;              // PenalizedScenarioCost of each outcome
  long long num_diverged = 0;
};

constexpr const char* kValidationProgressFormat = "t3tune-validation-progress/1";

// The rollouts of a validation on this process's `threads`, in blocks of `block` scenarios (scenario order),
// each finished block appended to `progress_path` (empty: none) as lines of tune_checkpoint.hpp's chained
// scheme: header {"format": kValidationProgressFormat, "identity": {"problem": fingerprint, "num_scenarios"}},
// then {"scenario": s, "outcome": {...}} per finished scenario. With `resume` the outcomes recorded there are
// taken instead of simulated (a torn last line dropped; another problem's file, an edited line, a scenario out
// of range or repeated: InputError naming the file and line). Each outcome is a pure function of its scenario,
// so the result is the same bytes however often the run was killed and resumed.
// *simulated (when not null): the rollouts run in this session.
std::vector<ScenarioOutcome> RunValidationRollouts(TuningProblem* problem, int threads, int block,
                                                   const std::string& progress_path, bool resume,
                                                   long long* simulated = nullptr);

// Prices the outcomes (the spec's divergence penalty) and counts the diverged ones.
ValidationResult MakeValidationResult(const TuningProblem& problem, std::vector<ScenarioOutcome> outcomes,
                                      double divergence_penalty);

CsvTable ValidationScenarioTable(const ValidationResult& r);
// {format, params, spec (path), scenarios, diverged: {count, rate, interval: {method, confidence, lower,
// upper}}, cost / tracking_rmse / energy: {count, mean, min, q05, q25, median, q75, q95, max} (terms over the
// finished rollouts only), worst: the `num_worst` highest costs (earliest first on ties) with name and scenario}
nlohmann::json ValidationSummaryJson(const TuningSpec& spec, const std::string& params_path,
                                     const ValidationResult& r, int num_worst = 10);

}  // namespace t3tune
