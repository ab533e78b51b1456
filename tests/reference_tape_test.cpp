// The rollout's reference tape (src/sim/reference_tape.hpp): a rollout that reads F(zd) from the tape has the
// bits of one that evaluates F live, for every plant kind, with sub-steps, noise and a divergence, and the
// model plant's extrapolation statistic is the same; the plant is then evaluated only at z.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>

#include "t3tune/control/controller_config.hpp"
#include "t3tune/dynamics/builtin_plant.hpp"
#include "t3tune/dynamics/expression_plant.hpp"
#include "t3tune/dynamics/model_plant.hpp"
#include "t3tune/sim/rollout.hpp"

namespace t3tune {
namespace {

// Counts F evaluations of the case-study F + d.
class CountingPlant final : public UnknownDynamics {
 public:
  double F(const double* z, double, const double*) const override {
    ++calls;
    return z[0] + z[1] * z[1] + z[2];
  }
  double D(double t, const double*) const override { return std::sin(0.1 * M_PI * t); }
  std::unique_ptr<UnknownDynamics> Clone() const override { return std::make_unique<CountingPlant>(); }
  nlohmann::json Describe() const override { return {{"kind", "counting"}}; }
  mutable long calls = 0;
};

void ExpectSameBits(double a, double b, const char* what) {
  EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0) << what << ": " << a << " vs " << b;
}

// Rolls `s` out twice on a taped workspace (the second reads the tape) and once live; all three agree bit for bit.
void ExpectTapeGivesTheLiveBits(const Scenario& s) {
  const ControllerConfig config = MakeControllerConfig(ControllerPreset::kDefault);
  RolloutWorkspace taped(config), live(config);
  live.use_reference_tape = false;
  Trajectory a, b, c;
  const RolloutResult first = Simulate(config, s, &taped, &a);
  const RolloutResult second = Simulate(config, s, &taped, &b);
  const RolloutResult reference = Simulate(config, s, &live, &c);
  for (const RolloutResult* r : {&first, &second}) {
    EXPECT_EQ(r->status, reference.status);
    EXPECT_EQ(r->reason, reference.reason);
    EXPECT_EQ(r->rhs_evaluations, reference.rhs_evaluations);
    ExpectSameBits(r->diverged_time, reference.diverged_time, "diverged_time");
    ExpectSameBits(r->metrics.tracking_rmse, reference.metrics.tracking_rmse, "tracking_rmse");
    ExpectSameBits(r->metrics.estimation_rmse, reference.metrics.estimation_rmse, "estimation_rmse");
    ExpectSameBits(r->metrics.energy, reference.metrics.energy, "energy");
    ExpectSameBits(r->metrics.total_variation, reference.metrics.total_variation, "total_variation");
    ExpectSameBits(r->model_extrapolation, reference.model_extrapolation, "model_extrapolation");
  }
  for (const Trajectory* t : {&a, &b}) {
    ASSERT_EQ(t->rows.size(), c.rows.size());
    for (size_t k = 0; k < c.rows.size(); ++k) {
      for (int i = 0; i < 3; ++i) {
        ExpectSameBits(t->rows[k].e[i], c.rows[k].e[i], "e");
        ExpectSameBits(t->rows[k].zd[i], c.rows[k].zd[i], "zd");
      }
      ExpectSameBits(t->rows[k].f_true, c.rows[k].f_true, "f_true");
      ExpectSameBits(t->rows[k].out.u[0], c.rows[k].out.u[0], "u1");
      if (::testing::Test::HasFailure()) return;
    }
  }
}

TEST(ReferenceTape, BuiltinCaseStudyHasTheLiveBits) {
  Scenario s;
  s.t_final = 3.0;
  ExpectTapeGivesTheLiveBits(s);
}

TEST(ReferenceTape, SubstepsAndNoiseHaveTheLiveBits) {
  Scenario s;
  s.t_final = 2.0;
  s.ts = 5e-3;
  s.dt = 1e-3;  // 5 RK4 sub-steps per sample
  s.process_noise_variance = 0.05;
  s.measurement_noise_variance = 1e-4;
  ExpectTapeGivesTheLiveBits(s);
  const ControllerConfig config = MakeControllerConfig(ControllerPreset::kDefault);
  RolloutWorkspace ws(config);
  const RolloutResult r = Simulate(config, s, &ws);
  EXPECT_FALSE(r.diverged()) << r.reason;  // the comparison covered the whole horizon
  EXPECT_EQ(r.rhs_evaluations, 4L * 5 * s.NumSteps());
}

TEST(ReferenceTape, ExpressionPlantAndItsDivergenceHaveTheLiveBits) {
  Scenario s;
  s.t_final = 2.0;
  s.plant = std::make_shared<ExpressionPlant>("z1 + z2^2 + z3", "sin(0.1*_pi*t)");
  ExpectTapeGivesTheLiveBits(s);
  s.plant = std::make_shared<ExpressionPlant>("t > 0.5 ? sqrt(-1) : z1 + z2^2 + z3", "0");
  ExpectTapeGivesTheLiveBits(s);
}

// A model plant whose box the loop leaves for a while (z1(0) = zd1(0) + 1 = 1 lies outside [-0.5, 0.5]; the
// reference follows the model, so zd stays small): the tape's reads count as evaluations, so
// model_extrapolation is the live one (strictly between 0 and 1 here).
TEST(ReferenceTape, ModelPlantKeepsItsExtrapolationStatistic) {
  FlsModel model = FlsModel::MakeGrid(FlsType::kT3, {"z1", "z3"}, {{-0.5, 0.5}, {-1.5, 1.5}}, {5, 5});
  for (size_t r = 0; r < model.upper_rules.size(); ++r) {
    model.upper_rules[r] = model.lower_rules[r] = 0.1 * static_cast<double>(r % 7) - 0.3;
  }
  Scenario s;
  s.t_final = 4.0;
  s.plant = std::make_shared<ModelPlant>(model, "grid");
  ExpectTapeGivesTheLiveBits(s);
  const ControllerConfig config = MakeControllerConfig(ControllerPreset::kDefault);
  RolloutWorkspace ws(config);
  const RolloutResult r = Simulate(config, s, &ws);
  EXPECT_GT(r.model_extrapolation, 0.05);
  EXPECT_LT(r.model_extrapolation, 0.95);
}

// With the tape a rollout evaluates F only at z: once per sample (the truth) and once per RK4 stage, against
// live: at zd twice per sample (the reference sample, the truth) and once per stage, and at z as with the tape. The tape is kept for the last kMaxTapes scenarios of the workspace.
TEST(ReferenceTape, PlantIsEvaluatedOnlyAtTheState) {
  auto plant = std::make_shared<CountingPlant>();
  Scenario s;
  s.t_final = 1.0;
  s.plant = plant;
  const ControllerConfig config = MakeControllerConfig(ControllerPreset::kDefault);
  RolloutWorkspace ws(config);
  const long n = s.NumSteps();
  auto calls_of_one_rollout = [&](const Scenario& scenario) {
    Simulate(config, scenario, &ws);
    const auto& clone = static_cast<const CountingPlant&>(ws.PlantFor(scenario));
    const long calls = clone.calls;
    clone.calls = 0;
    return calls;
  };
  EXPECT_EQ(calls_of_one_rollout(s), 2 * (n + 1 + 4 * n));  // recording (zd) + the rollout itself (z)
  EXPECT_EQ(calls_of_one_rollout(s), (n + 1) + 4 * n);
  Scenario other = s;
  other.t_final = 0.5;  // another grid: its own tape
  calls_of_one_rollout(other);
  EXPECT_EQ(calls_of_one_rollout(s), (n + 1) + 4 * n);  // the first tape is still held
  ws.use_reference_tape = false;
  EXPECT_EQ(calls_of_one_rollout(s), 3 * (n + 1) + 8 * n);  // live: zd for the sample and the truth, and z
}

}  // namespace
}  // namespace t3tune
