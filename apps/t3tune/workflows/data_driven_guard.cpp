#include "workflows/data_driven_guard.hpp"

#include <algorithm>
#include <cstdio>
#include <numeric>
#include <stdexcept>

#include "workflows/main_job.hpp"

namespace t3tune {

EdgeSlopePlant::EdgeSlopePlant(const FlsModel& model, std::string source)
    : model_(std::make_unique<ModelPlant>(model, source)), source_(std::move(source)) {
  for (const FlsInput& in : model.inputs) {
    static const char* kNames[4] = {"z1", "z2", "z3", "t"};
    input_index_.push_back(static_cast<int>(std::find(kNames, kNames + 4, in.name) - kNames));  // checked above
    std::vector<double> c = in.centres;
    std::sort(c.begin(), c.end());
    c.erase(std::unique(c.begin(), c.end()), c.end());
    lo_.push_back(c.front());
    hi_.push_back(c.back());
    // The last interval between centres at each edge (an input with one centre is constant: no slope).
    lo_step_.push_back(c.size() > 1 ? c[1] - c[0] : 0.0);
    hi_step_.push_back(c.size() > 1 ? c[c.size() - 1] - c[c.size() - 2] : 0.0);
  }
}

EdgeSlopePlant::EdgeSlopePlant(const EdgeSlopePlant& other)
    : model_(std::make_unique<ModelPlant>(other.model_->model(), other.source_)),
      source_(other.source_),
      input_index_(other.input_index_),
      lo_(other.lo_),
      hi_(other.hi_),
      lo_step_(other.lo_step_),
      hi_step_(other.hi_step_) {}

double EdgeSlopePlant::At(const double* v, const double* u) const { return model_->F(v, v[3], u); }

double EdgeSlopePlant::F(const double* z, double t, const double* u) const {
  double v[4] = {z[0], z[1], z[2], t};
  double c[4] = {z[0], z[1], z[2], t};
  for (size_t i = 0; i < input_index_.size(); ++i) {
    double& ci = c[input_index_[i]];
    ci = std::min(std::max(ci, lo_[i]), hi_[i]);
  }
  const double inside = At(c, u);
  double f = inside;
  for (size_t i = 0; i < input_index_.size(); ++i) {
    const int k = input_index_[i];
    const double outside = v[k] - c[k];
    if (outside == 0.0 || k == 3) continue;  // inside, or time (not a state: no trend to continue)
    const double h = outside > 0.0 ? hi_step_[i] : -lo_step_[i];
    if (h == 0.0) continue;
    double back[4] = {c[0], c[1], c[2], c[3]};
    back[k] -= h;
    f += (inside - At(back, u)) / h * outside;
  }
  return f;
}

std::unique_ptr<UnknownDynamics> EdgeSlopePlant::Clone() const {
  return std::unique_ptr<UnknownDynamics>(new EdgeSlopePlant(*this));
}

nlohmann::json EdgeSlopePlant::Describe() const {
  return {{"kind", "model"}, {"file", source_}, {"outside", "edge slope"}};
}

bool GuardOptions::IsValid(std::string* why) const {
  if (candidates < 1) return (*why = "GuardOptions::candidates must be >= 1"), false;
  return true;
}

std::string GuardResult::Summary() const {
  char buf[256];
  if (accepted) {
    std::snprintf(buf, sizeof(buf), "accepted the tuner's evaluation %d (rank %d by model cost, %d tried)", evaluation,
                  rank, tried);
  } else {
    std::snprintf(buf, sizeof(buf), "FALLBACK to the default gains: none of the tuner's best %d evaluations beat them"
                  " on every validation plant", tried);
  }
  return buf;
}

std::vector<std::pair<std::string, PlantPtr>> GuardPlants(const FlsModel& model, const std::vector<FlsModel>& held_out) {
  // The continuation first: it is the plant that rejects most candidates (so a rejection costs one pass).
  std::vector<std::pair<std::string, PlantPtr>> plants;
  plants.emplace_back("edge-slope continuation", std::make_shared<EdgeSlopePlant>(model, "the tuning model"));
  for (size_t k = 0; k < held_out.size(); ++k) {
    const std::string name = "held-out bootstrap model " + std::to_string(k);
    plants.emplace_back(name, std::make_shared<ModelPlant>(held_out[k], name));
  }
  return plants;
}

GuardResult GuardTunedGains(const TuningSpec& spec, const std::vector<std::pair<std::string, PlantPtr>>& plants,
                            const TuneSummary& tune, const GuardOptions& options, int threads) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument(why);
  if (plants.empty()) throw std::invalid_argument("GuardTunedGains: no validation plants");
  if (tune.history.empty()) throw std::invalid_argument("GuardTunedGains: the tuner's history is empty");
  std::vector<TuningSpec> specs;
  GuardResult g;
  for (const auto& [name, plant] : plants) {
    specs.push_back(SpecOnPlants(spec, {plant}));
    g.plants.push_back({name, EvaluateSpec(specs.back(), tune.initial.x, threads).cost, 0.0});
    g.plants.back().chosen_cost = g.plants.back().default_cost;
  }
  // The candidates: finished evaluations better than the defaults on the tuning model, best first (ties by
  // history order, so the choice is the same whatever the thread count).
  std::vector<int> order;
  for (size_t i = 1; i < tune.history.size(); ++i) {
    if (tune.history[i].num_diverged == 0 && tune.history[i].cost < tune.initial.cost) order.push_back(static_cast<int>(i));
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return tune.history[static_cast<size_t>(a)].cost < tune.history[static_cast<size_t>(b)].cost; });
  g.x = tune.initial.x;
  for (size_t r = 0; r < order.size() && g.tried < options.candidates; ++r) {
    const std::vector<double>& x = tune.history[static_cast<size_t>(order[r])].x;
    if (r > 0 && x == tune.history[static_cast<size_t>(order[r - 1])].x) continue;  // a repeated point
    ++g.tried;
    std::vector<double> costs;
    for (size_t p = 0; p < specs.size(); ++p) {
      costs.push_back(EvaluateSpec(specs[p], x, threads).cost);
      if (!(costs.back() < g.plants[p].default_cost)) break;  // rejected: no need to simulate the rest
    }
    if (costs.size() < specs.size() || !(costs.back() < g.plants.back().default_cost)) continue;
    g.accepted = true;
    g.evaluation = order[r];
    g.rank = static_cast<int>(r);
    g.x = x;
    for (size_t p = 0; p < specs.size(); ++p) g.plants[p].chosen_cost = costs[p];
    break;
  }
  return g;
}

}  // namespace t3tune
