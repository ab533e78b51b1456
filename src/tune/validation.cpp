#include "t3tune/tune/validation.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include <filesystem>
#include <limits>

#include "t3tune/core/atomic_file.hpp"
#include "t3tune/io/sim_config.hpp"
#include "t3tune/tune/aggregate.hpp"
#include "t3tune/tune/scenario_executor.hpp"
#include "t3tune/tune/tune_checkpoint.hpp"

namespace t3tune {
namespace {

nlohmann::json Number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

// count, mean (summed in scenario order) and quantiles (type 7, as the tuner's aggregate) of the finite values.
nlohmann::json Distribution(const std::vector<double>& values) {
  std::vector<double> v;
  for (double x : values) {
    if (std::isfinite(x)) v.push_back(x);
  }
  nlohmann::json j = {{"count", v.size()}};
  if (v.empty()) return j;
  double sum = 0.0;
  for (double x : v) sum += x;
  j["mean"] = sum / static_cast<double>(v.size());
  const auto q = [&](double p) { return AggregateCosts(v, TuneAggregate::kQuantile, p); };
  j["min"] = q(0.0);
  j["q05"] = q(0.05);
  j["q25"] = q(0.25);
  j["median"] = q(0.5);
  j["q75"] = q(0.75);
  j["q95"] = q(0.95);
  j["max"] = q(1.0);
  return j;
}

int TermIndex(const ValidationResult& r, const std::string& name) {
  const auto it = std::find(r.term_names.begin(), r.term_names.end(), name);
  return it == r.term_names.end() ? -1 : static_cast<int>(it - r.term_names.begin());
}

// A term over the finished rollouts (a diverged rollout's RMSE covers only the part it survived).
std::vector<double> FinishedTerm(const ValidationResult& r, int term) {
  std::vector<double> v;
  for (const ScenarioOutcome& o : r.outcomes) {
    if (!o.diverged && term >= 0 && static_cast<size_t>(term) < o.terms.size()) v.push_back(o.terms[term]);
  }
  return v;
}

}  // namespace

std::vector<ScenarioOutcome> RunValidationRollouts(TuningProblem* problem, int threads, int block,
                                                   const std::string& progress_path, bool resume,
                                                   long long* simulated) {
  const int n = problem->NumScenarios();
  const nlohmann::json identity = {{"problem", problem->Fingerprint()}, {"num_scenarios", n}};
  std::vector<ScenarioOutcome> outcomes(static_cast<size_t>(n));
  std::vector<bool> done(static_cast<size_t>(n), false);
  CheckpointAppender progress;
  if (resume && std::filesystem::exists(progress_path)) {
    const ChainedLines read = ReadChainedLines(ReadFileToString(progress_path), progress_path, kValidationProgressFormat);
    for (size_t k = 0; k < read.lines.size(); ++k) {
      const std::string where = progress_path + ":" + std::to_string(k + 1);
      const JsonNode line(read.lines[k], "", where);
      if (k == 0) {
        line.CheckKeys({"checksum", "format", "identity"});
        if (read.lines[0].at("identity") != identity) {
          line.Get("identity").Fail("written by a different validation (spec, gains or scenarios differ); rerun "
                                    "without --resume");
        }
        continue;
      }
      line.CheckKeys({"checksum", "scenario", "outcome"});
      const size_t s = static_cast<size_t>(line.Get("scenario").Integer(0, n - 1));
      if (done[s]) line.Get("scenario").Fail("recorded twice");
      outcomes[s] = OutcomeFromJson(line.Get("outcome"));
      done[s] = true;
    }
    progress.Continue(progress_path, read.valid_bytes, read.last_checksum);
  } else if (!progress_path.empty()) {
    progress.StartNewWithHeader(progress_path, {{"format", kValidationProgressFormat}, {"identity", identity}});
  }
  problem->PrepareThreads(threads);
  std::vector<int> todo;
  for (int s = 0; s < n; ++s) {
    if (!done[static_cast<size_t>(s)]) todo.push_back(s);
  }
  if (simulated != nullptr) *simulated = static_cast<long long>(todo.size());
  for (size_t first = 0; first < todo.size(); first += static_cast<size_t>(block)) {
    const std::vector<int> part(todo.begin() + static_cast<long>(first),
                                todo.begin() + static_cast<long>(std::min(todo.size(), first + static_cast<size_t>(block))));
    std::vector<ScenarioOutcome> got;
    EvaluateScenarioSubset(problem, {}, part, threads, &got, [] { return false; });
    for (size_t i = 0; i < part.size(); ++i) {
      outcomes[static_cast<size_t>(part[i])] = got[i];
      if (!progress_path.empty()) progress.AddLine({{"scenario", part[i]}, {"outcome", OutcomeToJson(got[i])}});
    }
    if (!progress_path.empty()) progress.Flush(0.0, false);
  }
  return outcomes;
}

RateInterval WilsonInterval(long long failures, long long trials, double z) {
  if (trials <= 0 || failures < 0 || failures > trials) {
    throw std::invalid_argument("WilsonInterval: need 0 <= failures <= trials, trials > 0");
  }
  const double n = static_cast<double>(trials), p = static_cast<double>(failures) / n, z2 = z * z;
  const double denom = 1.0 + z2 / n;
  const double centre = (p + z2 / (2.0 * n)) / denom;
  const double half = z / denom * std::sqrt(p * (1.0 - p) / n + z2 / (4.0 * n * n));
  return {p, std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

ValidationResult MakeValidationResult(const TuningProblem& problem, std::vector<ScenarioOutcome> outcomes,
                                      double divergence_penalty) {
  ValidationResult r;
  r.term_names = problem.TermNames();
  for (int s = 0; s < problem.NumScenarios(); ++s) r.scenario_names.push_back(problem.ScenarioName(s));
  r.outcomes = std::move(outcomes);
  for (ScenarioOutcome& o : r.outcomes) {
    o.diverged = o.diverged || !std::isfinite(o.cost);
    r.costs.push_back(PenalizedScenarioCost(o, divergence_penalty));
    r.num_diverged += o.diverged;
  }
  return r;
}

CsvTable ValidationScenarioTable(const ValidationResult& r) {
  const size_t n = r.outcomes.size();
  std::vector<double> index(n), diverged(n), progress(n);
  std::vector<std::vector<double>> terms(r.term_names.size(), std::vector<double>(n));
  for (size_t s = 0; s < n; ++s) {
    const ScenarioOutcome& o = r.outcomes[s];
    index[s] = static_cast<double>(s);
    diverged[s] = o.diverged ? 1.0 : 0.0;
    progress[s] = o.diverged ? o.progress : 1.0;
    for (size_t t = 0; t < terms.size(); ++t) terms[t][s] = t < o.terms.size() ? o.terms[t] : NAN;
  }
  CsvTable table;
  table.AddColumn("scenario", index);
  table.AddColumn("diverged", diverged);
  table.AddColumn("cost", r.costs);
  table.AddColumn("progress", progress);
  for (size_t t = 0; t < terms.size(); ++t) table.AddColumn(r.term_names[t], terms[t]);
  return table;
}

nlohmann::json ValidationSummaryJson(const TuningSpec& spec, const std::string& params_path,
                                     const ValidationResult& r, int num_worst) {
  const long long n = static_cast<long long>(r.outcomes.size());
  const RateInterval ci = WilsonInterval(r.num_diverged, n);
  std::vector<size_t> order(r.outcomes.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return r.costs[a] > r.costs[b]; });
  nlohmann::json worst = nlohmann::json::array();
  for (size_t k = 0; k < order.size() && k < static_cast<size_t>(num_worst); ++k) {
    const size_t s = order[k];
    nlohmann::json terms = nlohmann::json::object();
    for (size_t t = 0; t < r.term_names.size() && t < r.outcomes[s].terms.size(); ++t) {
      terms[r.term_names[t]] = Number(r.outcomes[s].terms[t]);
    }
    worst.push_back({{"scenario", s},
                     {"name", r.scenario_names[s]},
                     {"cost", r.costs[s]},
                     {"diverged", r.outcomes[s].diverged},
                     {"terms", terms},
                     {"definition", ScenarioToJson(spec.scenarios[s].config.scenario)}});
  }
  return {{"format", kValidationFormat},
          {"params", params_path},
          {"spec", spec.path},
          {"description", spec.description},
          {"scenarios", n},
          {"diverged",
           {{"count", r.num_diverged},
            {"rate", ci.rate},
            {"interval", {{"method", "wilson"}, {"confidence", 0.95}, {"lower", ci.lower}, {"upper", ci.upper}}}}},
          {"cost", Distribution(r.costs)},
          {"tracking_rmse", Distribution(FinishedTerm(r, TermIndex(r, "tracking_rmse")))},
          {"energy", Distribution(FinishedTerm(r, TermIndex(r, "energy")))},
          {"worst", worst}};
}

}  // namespace t3tune
