#include "t3tune/tune/rollout_problem.hpp"

#include <stdexcept>

namespace t3tune {

RolloutProblem::RolloutProblem(const TuningSpec& spec) : spec_(spec) {
  if (spec_.scenarios.empty()) throw std::invalid_argument("RolloutProblem: the spec has no scenarios");
  cost_terms_.push_back(std::make_shared<WeightedMetricsCost>(spec_.weights));
  cost_terms_.insert(cost_terms_.end(), spec_.extra_cost_terms.begin(), spec_.extra_cost_terms.end());
}

std::vector<TuningVariable> RolloutProblem::Variables() const {
  std::vector<TuningVariable> v;
  for (const TunedGain& g : spec_.variables) v.push_back(g.variable);
  return v;
}

std::vector<std::string> RolloutProblem::TermNames() const {
  return {"tracking_rmse", "energy", "estimation_rmse", "peak_u", "saturated_fraction",
          "total_variation", "final_error", "diverged_time"};
}

void RolloutProblem::PrepareThreads(int num_threads) {
  slots_.clear();
  slots_.resize(static_cast<size_t>(num_threads));
  for (ThreadSlot& s : slots_) {
    s.config = spec_.scenarios[0].config.controller;
    s.workspace = std::make_unique<RolloutWorkspace>(s.config);
  }
}

ControllerConfig RolloutProblem::ControllerAt(const std::vector<double>& x, int scenario) const {
  if (x.size() != spec_.variables.size()) {
    throw std::invalid_argument("RolloutProblem: expected " + std::to_string(spec_.variables.size()) +
                                " variables, got " + std::to_string(x.size()));
  }
  ControllerConfig c = spec_.scenarios[static_cast<size_t>(scenario)].config.controller;
  for (size_t i = 0; i < x.size(); ++i) c.gains.Set(spec_.variables[i].id, x[i]);
  return c;
}

ScenarioOutcome RolloutProblem::Outcome(const RolloutResult& r, const Scenario& scenario, const CostWeights& weights) {
  ScenarioOutcome o;
  const RolloutMetrics& m = r.metrics;
  o.terms = {m.tracking_rmse, m.energy, m.estimation_rmse, m.peak_u, m.saturated_fraction,
             m.total_variation, m.final_error, r.diverged() ? r.diverged_time : scenario.t_final};
  o.diverged = r.diverged();
  if (o.diverged) {
    o.progress = scenario.t_final > 0.0 ? r.diverged_time / scenario.t_final : 0.0;
    o.cost = 0.0;  // not read: the tuner prices divergence
  } else {
    o.cost = RolloutCost(m, false, scenario.t_final, scenario.t_final, weights);
  }
  return o;
}

ScenarioOutcome RolloutProblem::EvaluateScenario(const std::vector<double>& x, int scenario, int thread) {
  ThreadSlot& slot = slots_.at(static_cast<size_t>(thread));
  const SpecScenario& member = spec_.scenarios[static_cast<size_t>(scenario)];
  // Copy-assign reuses the slot's storage; the members differ at most in ts, the gains are set below.
  slot.config = member.config.controller;
  for (size_t i = 0; i < x.size(); ++i) slot.config.gains.Set(spec_.variables[i].id, x[i]);
  const RolloutResult r = Simulate(slot.config, member.config.scenario, slot.workspace.get());
  ScenarioOutcome o = Outcome(r, member.config.scenario, spec_.weights);
  if (!o.diverged && cost_terms_.size() > 1) {
    o.cost = TotalCost(cost_terms_, r, member.config.scenario, spec_.weights.max_finite_cost);
  }
  return o;
}

std::string RolloutProblem::Fingerprint() const {
  nlohmann::json j = TuningSpecToJson(spec_);
  j.erase("description");  // wording and file names may change between sessions; the problem may not
  j.erase("config");
  return j.dump();
}

}  // namespace t3tune
