#include "t3tune/tune/tune_outputs.hpp"

#include <cmath>
#include <stdexcept>

#include "t3tune/core/json_file.hpp"
#include "t3tune/tune/rollout_problem.hpp"

namespace t3tune {
namespace {

nlohmann::json Number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json Breakdown(const TuneSummary& s, const EvaluationRecord& r, size_t scenario) {
  nlohmann::json j = nlohmann::json::object();
  if (scenario >= r.outcomes.size()) return j;
  const ScenarioOutcome& o = r.outcomes[scenario];
  j["cost"] = Number(r.scenario_costs[scenario]);
  j["diverged"] = o.diverged || !std::isfinite(o.cost);
  for (size_t t = 0; t < s.term_names.size() && t < o.terms.size(); ++t) j[s.term_names[t]] = Number(o.terms[t]);
  return j;
}

}  // namespace

nlohmann::json TunedParametersJson(const TuningSpec& spec, const TuneSummary& summary) {
  if (summary.history.empty()) throw std::invalid_argument("TunedParametersJson: empty history");
  nlohmann::json gains = nlohmann::json::object();
  for (size_t i = 0; i < spec.variables.size(); ++i) gains[spec.variables[i].variable.name] = summary.best.x[i];
  const RolloutProblem problem(spec);
  return {{"format", kTunedFormat},
          {"gains", gains},
          {"controller", ControllerConfigToJson(problem.ControllerAt(summary.best.x, 0))},
          // The ensemble's first member: its plant, reference, start and ts (simulate --params runs it).
          {"scenario", ScenarioToJson(spec.scenarios[0].config.scenario)},
          {"provenance",
           {{"tool", "t3tune"},
            {"version", T3TUNE_VERSION},
            {"spec", spec.path},
            {"config", spec.config_path},
            {"algorithm", TuneAlgorithmToString(summary.algorithm)},
            {"starts", summary.num_starts},
            {"seed", summary.seed},
            {"evaluations", summary.evaluations},
            {"initial_cost", summary.initial.cost},
            {"best_cost", summary.best.cost}}}};
}

CsvTable TuneHistoryTable(const TuneSummary& s) {
  const size_t n = s.history.size();
  std::vector<double> evaluation(n), start(n), index(n), cost(n), best(n), diverged(n);
  std::vector<std::vector<double>> vars(s.variable_names.size(), std::vector<double>(n));
  std::vector<std::vector<double>> per(s.scenario_names.size(), std::vector<double>(n));
  double running = 0.0;
  for (size_t k = 0; k < n; ++k) {
    const EvaluationRecord& r = s.history[k];
    running = k == 0 ? r.cost : std::min(running, r.cost);
    evaluation[k] = static_cast<double>(k);
    start[k] = r.start;
    index[k] = r.index_in_start;
    cost[k] = r.cost;
    best[k] = running;
    diverged[k] = r.num_diverged;
    for (size_t i = 0; i < vars.size(); ++i) vars[i][k] = r.x[i];
    for (size_t i = 0; i < per.size(); ++i) per[i][k] = r.scenario_costs[i];
  }
  CsvTable t;
  t.AddColumn("evaluation", evaluation);
  t.AddColumn("start", start);
  t.AddColumn("index_in_start", index);
  t.AddColumn("cost", cost);
  t.AddColumn("best_cost", best);
  t.AddColumn("num_diverged", diverged);
  for (size_t i = 0; i < vars.size(); ++i) t.AddColumn(s.variable_names[i], vars[i]);
  for (size_t i = 0; i < per.size(); ++i) t.AddColumn("cost_" + s.scenario_names[i], per[i]);
  return t;
}

nlohmann::json TuneSummaryJson(const TuningSpec& spec, const TuneSummary& s) {
  nlohmann::json variables = nlohmann::json::array();
  for (size_t i = 0; i < spec.variables.size(); ++i) {
    const TuningVariable& v = spec.variables[i].variable;
    variables.push_back({{"name", v.name}, {"lower", v.lower}, {"upper", v.upper}, {"log_scale", v.log_scale},
                         {"initial", s.initial.x[i]}, {"best", s.best.x[i]}});
  }
  nlohmann::json scenarios = nlohmann::json::array();
  for (size_t k = 0; k < spec.scenarios.size(); ++k) {
    scenarios.push_back({{"name", spec.scenarios[k].name},
                         {"scenario", ScenarioToJson(spec.scenarios[k].config.scenario)},
                         {"before", Breakdown(s, s.initial, k)},
                         {"after", Breakdown(s, s.best, k)}});
  }
  nlohmann::json starts = nlohmann::json::array();
  for (const TuneStartReport& r : s.starts) {
    starts.push_back({{"start_x", r.start_x}, {"evaluations", r.evaluations}, {"best_cost", r.best_cost},
                      {"nlopt_result", r.nlopt_result}});
  }
  const double improvement = s.initial.cost != 0.0 ? (s.initial.cost - s.best.cost) / std::fabs(s.initial.cost) : 0.0;
  return {{"initial_cost", s.initial.cost},
          {"best_cost", s.best.cost},
          {"improvement", improvement},
          {"algorithm", TuneAlgorithmToString(s.algorithm)},
          {"aggregate", TuneAggregateToString(s.aggregate)},
          {"quantile", s.quantile},
          {"termination", TuneTerminationToString(s.termination)},
          {"message", s.message},
          {"evaluations", s.evaluations},
          {"best_evaluation", s.best_evaluation},
          {"replayed_evaluations", s.replayed_evaluations},
          {"rollouts", s.rollouts},
          {"wall_seconds", s.wall_seconds},
          {"session_seconds", s.session_seconds},
          {"threads", s.num_threads},
          {"seed", s.seed},
          {"num_starts", s.num_starts},
          {"starts", starts},
          {"variables", variables},
          {"scenarios", scenarios},
          {"spec", TuningSpecToJson(spec)},
          {"spec_path", spec.path}};
}

void WriteTuneOutputs(const std::string& dir, const TuningSpec& spec, const TuneSummary& summary) {
  WriteJsonFileAtomic(dir + "/tuned.json", TunedParametersJson(spec, summary));
  WriteCsvAtomic(dir + "/history.csv", TuneHistoryTable(summary));
  WriteJsonFileAtomic(dir + "/summary.json", TuneSummaryJson(spec, summary));
}

}  // namespace t3tune
