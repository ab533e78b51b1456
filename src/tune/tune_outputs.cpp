#include "t3tune/tune/tune_outputs.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <system_error>
#include <stdexcept>

#include "t3tune/core/json_file.hpp"
#include "t3tune/tune/rollout_problem.hpp"
#include "t3tune/tune/tune_history.hpp"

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
  CsvTable t;
  t.names = HistoryColumnNames(s.variable_names, s.scenario_names);
  t.columns.assign(t.names.size(), std::vector<double>(s.history.size()));
  double best = 0.0;
  for (size_t k = 0; k < s.history.size(); ++k) {
    best = k == 0 ? s.history[k].cost : std::min(best, s.history[k].cost);
    const std::vector<double> row = HistoryRow(k, s.history[k], best);
    for (size_t c = 0; c < row.size() && c < t.columns.size(); ++c) t.columns[c][k] = row[c];
  }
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
          {"seed", s.seed},
          {"num_starts", s.num_starts},
          {"starts", starts},
          {"variables", variables},
          {"scenarios", scenarios},
          {"spec", TuningSpecToJson(spec)},
          {"spec_path", spec.path}};
}

nlohmann::json TuneSessionJson(const TuneSummary& s) {
  const ExecutorStats& e = s.executor;
  return {{"processes", s.num_processes},
          {"threads_per_process", s.num_threads},
          {"replayed_evaluations", s.replayed_evaluations},
          {"rollouts", s.rollouts},
          {"wall_seconds", s.wall_seconds},
          {"session_seconds", s.session_seconds},
          {"bytes_sent", e.bytes_sent},
          {"bytes_received", e.bytes_received},
          {"coordinator_wait_seconds", e.wait_seconds}};
}

void WriteTuneOutputs(const std::string& dir, const TuningSpec& spec, const TuneSummary& summary) {
  WriteJsonFileAtomic(dir + "/tuned.json", TunedParametersJson(spec, summary));
  // The tuner streams history.csv when TuneOptions::history_path names this file; else it is written here.
  const std::string history = dir + "/history.csv";
  std::error_code ec;
  if (summary.history_path.empty() || !std::filesystem::equivalent(summary.history_path, history, ec)) {
    WriteCsvAtomic(history, TuneHistoryTable(summary));
  }
  WriteJsonFileAtomic(dir + "/summary.json", TuneSummaryJson(spec, summary));
  WriteJsonFileAtomic(dir + "/session.json", TuneSessionJson(summary));
}

}  // namespace t3tune
