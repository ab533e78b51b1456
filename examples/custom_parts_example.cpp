// A library user's own robot, reference, controller and cost term, plugged into t3tune without editing it:
//   - MyDynamics: the unknown part F + d of one's own robot (UnknownDynamics), also registered as a config kind;
//   - SCurve: one's own path (PathReference: give the path and its derivatives, the chart does the rest);
//   - KinematicController: a classical chained-form tracking law (Controller), beside t3tune's own;
//   - FinalLateralError: an extra cost term for the tuner (CostTerm).
// Built and run by CI (examples/CMakeLists.txt); exits non-zero if a run does not behave.
#include <cmath>
#include <cstdio>
#include <memory>

#include "t3tune/control/controller_config.hpp"
#include "t3tune/control/controller_interface.hpp"
#include "t3tune/dynamics/path_reference.hpp"
#include "t3tune/dynamics/plant.hpp"
#include "t3tune/io/scenario_registry.hpp"
#include "t3tune/io/sim_config.hpp"
#include "t3tune/sim/cost_term.hpp"
#include "t3tune/sim/rollout.hpp"
#include "t3tune/tune/rollout_problem.hpp"
#include "t3tune/tune/tuner.hpp"
#include "t3tune/tune/tuning_spec.hpp"

namespace {

using namespace t3tune;

// z3' = F + z2 u1 + d with a drift pulling the heading back and a wind gust.
class MyDynamics final : public UnknownDynamics {
 public:
  explicit MyDynamics(double stiffness) : stiffness_(stiffness) {}
  double F(const double* z, double, const double*) const override { return -stiffness_ * std::sin(z[1]) - 0.1 * z[2]; }
  double D(double t, const double*) const override { return t > 3.0 && t < 4.0 ? 0.3 : 0.0; }
  std::unique_ptr<UnknownDynamics> Clone() const override { return std::make_unique<MyDynamics>(stiffness_); }
  nlohmann::json Describe() const override { return {{"kind", "my_robot"}, {"stiffness", stiffness_}}; }

 private:
  double stiffness_;
};

// x = v t, y = a (1 - cos(w t)): an S-shaped path, followed in the x-chart.
class SCurve final : public PathReference {
 public:
  SCurve(double v, double a, double w) : PathReference(XChart()), v_(v), a_(a), w_(w) {}
  PathPoint Path(double t) const override {
    PathPoint p;
    p.x[0] = v_ * t;
    p.x[1] = v_;
    const double c = std::cos(w_ * t), s = std::sin(w_ * t);
    p.y[0] = a_ * (1.0 - c);
    p.y[1] = a_ * w_ * s;
    p.y[2] = a_ * w_ * w_ * c;
    p.y[3] = -a_ * w_ * w_ * w_ * s;
    return p;
  }
  nlohmann::json Describe() const override { return {{"kind", "s_curve"}}; }

 private:
  double v_, a_, w_;
};

// u1 = ud1 - k1 e1, u2 = ud2 - k2 ud1 e3 - k3 |ud1| e2 (measured errors only; the estimate of Delta is 0).
class KinematicController final : public Controller {
 public:
  void Reset() override {}
  ControllerOutput Step(const ControllerInput& in) override {
    ControllerOutput o;
    for (int i = 0; i < 3; ++i) o.e[i] = in.z[i] - in.ref.zd[i];
    const double ud1 = in.ref.ud[0];
    o.u[0] = ud1 - 2.0 * o.e[0];
    o.u[1] = in.ref.ud[1] - 4.0 * ud1 * o.e[2] - 4.0 * std::fabs(ud1) * o.e[1];
    return o;
  }
  std::unique_ptr<Controller> Clone() const override { return std::make_unique<KinematicController>(); }
};

// |e3| at the end of the run (the lateral offset in the x-chart), weighted.
class FinalLateralError final : public CostTerm {
 public:
  std::string Name() const override { return "final_lateral_error"; }
  double Value(const RolloutResult& r, const Scenario&) const override { return 0.5 * r.metrics.final_error; }
};

int Fail(const char* what) {
  std::fprintf(stderr, "custom_parts_example: %s\n", what);
  return 1;
}

}  // namespace

int main() {
  Scenario s;
  s.plant = std::make_shared<MyDynamics>(0.5);
  s.reference = std::make_shared<SCurve>(1.0, 0.5, 0.6);
  std::string why;
  if (!s.SetInitialPose({-0.2, 0.3, 0.1}, &why)) return Fail(why.c_str());
  s.t_final = 8.0;

  // One's own controller and t3tune's, on one's own robot and path.
  KinematicController mine;
  LoopWorkspace ws;
  const RolloutResult a = Simulate(&mine, s, &ws);
  FuzzySmcController fuzzy(MakeControllerConfig(ControllerPreset::kDefault));
  const RolloutResult b = Simulate(&fuzzy, s, &ws);
  std::printf("kinematic law: %s, tracking RMSE %.4f;  t3tune controller: %s, tracking RMSE %.4f\n",
              RolloutStatusToString(a.status), a.metrics.tracking_rmse, RolloutStatusToString(b.status),
              b.metrics.tracking_rmse);
  if (a.diverged() || b.diverged()) return Fail("a run diverged");

  // The robot as a config kind: `plant: {kind: my_robot, stiffness: 0.5}` in any config or tuning spec.
  ScenarioRegistry::Instance().AddPlant("my_robot", [](const YamlNode& block, const ScenarioContext&) -> PlantPtr {
    block.CheckKeys({"kind", "stiffness"});
    double stiffness = 1.0;
    ForKey(block, "stiffness", [&](const YamlNode& v) { stiffness = v.NonNegative(); });
    return std::make_shared<MyDynamics>(stiffness);
  });
  const SimConfig config = ParseSimConfig(
      "scenario:\n  plant: {kind: my_robot, stiffness: 0.5}\n  reference: {kind: lane_change, speed: 1}\n"
      "  t_final: 6\n",
      "inline.yaml", "");
  RolloutWorkspace rws(config.controller);
  const RolloutResult c = Simulate(config.controller, config.scenario, &rws);
  std::printf("registered plant kind on a lane change: %s, tracking RMSE %.4f\n", RolloutStatusToString(c.status),
              c.metrics.tracking_rmse);
  if (c.diverged()) return Fail("the registered plant's run diverged");

  // A short tuning with an extra cost term.
  TuningSpec spec = ParseTuningSpec(
      "variables: [q0, eta]\nobjective: {w_rmse: 1.0}\nscenarios:\n  base: {plant: {kind: my_robot}, reference: "
      "{kind: lane_change, speed: 1}, t_final: 6}\n  vary: {initial_error: [[0.2, 0, 0.3], [-0.2, 0.1, -0.3]]}\n"
      "budget: {max_evaluations: 20}\n",
      "inline_spec.yaml", "");
  spec.extra_cost_terms.push_back(std::make_shared<FinalLateralError>());
  spec.options.show_progress = false;
  RolloutProblem problem(spec);
  TuneSummary summary;
  Tune(spec.options, &problem, &summary);
  std::printf("tuning with the extra term: cost %.4f -> %.4f in %d evaluations\n", summary.initial.cost,
              summary.best.cost, summary.evaluations);
  if (!(summary.best.cost <= summary.initial.cost)) return Fail("tuning made the cost worse");
  return 0;
}
