// The plant kinds (dynamics/): expression and model plants in closed loop against the built-in case study,
// a Controller of one's own through the interface, actuator lag, starts from a state or a pose, and the
// statuses a run can end with.
#include <gtest/gtest.h>

#include <cmath>

#include "t3tune/control/controller_config.hpp"
#include "t3tune/control/controller_interface.hpp"
#include "t3tune/control/kinematic_controller.hpp"
#include "t3tune/dynamics/builtin_plant.hpp"
#include "t3tune/dynamics/expression_plant.hpp"
#include "t3tune/dynamics/model_plant.hpp"
#include "t3tune/dynamics/path_reference.hpp"
#include "t3tune/ident/dataset_generator.hpp"
#include "t3tune/ident/ident_log.hpp"
#include "t3tune/ident/identify.hpp"
#include "t3tune/core/csv_table.hpp"
#include "t3tune/io/sim_config.hpp"
#include "t3tune/sim/rollout.hpp"

namespace t3tune {
namespace {

// The case study written as formulas gives the built-in plant's closed loop. The built-in computes
// F(z) - F(zd) from differences while the formula plant subtracts two evaluations at |zd3| ~ 7e3, so the
// two agree to the rounding of that subtraction (~1e-12 of zd3), not to the bit.
TEST(ExpressionPlant, CaseStudyFormulasGiveTheBuiltInTrajectory) {
  const ControllerConfig config = MakeControllerConfig(ControllerPreset::kDefault);
  Scenario builtin, formula;
  formula.plant = std::make_shared<ExpressionPlant>("z1 + z2^2 + z3", "sin(0.1*_pi*t)");
  RolloutWorkspace ws(config);
  Trajectory a, b;
  const RolloutResult ra = Simulate(config, builtin, &ws, &a);
  const RolloutResult rb = Simulate(config, formula, &ws, &b);
  ASSERT_FALSE(ra.diverged());
  ASSERT_FALSE(rb.diverged());
  ASSERT_EQ(a.rows.size(), b.rows.size());
  double worst_z = 0.0, worst_u = 0.0;
  for (size_t k = 0; k < a.rows.size(); ++k) {
    for (int i = 0; i < 3; ++i) {
      worst_z = std::max(worst_z, std::fabs(a.rows[k].z[i] - b.rows[k].z[i]) / std::max(1.0, std::fabs(a.rows[k].z[i])));
    }
    for (int i = 0; i < 2; ++i) {
      worst_u = std::max(worst_u, std::fabs(a.rows[k].out.u[i] - b.rows[k].out.u[i]) / std::max(1.0, std::fabs(a.rows[k].out.u[i])));
    }
  }
  EXPECT_LT(worst_z, 1e-12);
  EXPECT_LT(worst_u, 1e-9);
  EXPECT_NEAR(rb.metrics.tracking_rmse / ra.metrics.tracking_rmse, 1.0, 1e-12);
  EXPECT_EQ(rb.model_extrapolation, -1.0);
}

TEST(ExpressionPlant, FormulaErrorsNameTheColumn) {
  try {
    ExpressionPlant p("z1 + * z2", "0");
    FAIL() << "no error";
  } catch (const FormulaError& e) {
    EXPECT_EQ(e.column(), 5);
    EXPECT_NE(std::string(e.what()).find("F = 'z1 + * z2'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ExpressionPlant("z4 + 1", "0"), FormulaError);  // unknown variable
  EXPECT_THROW(ExpressionPlant("z1", "sin(t"), FormulaError);  // d, unbalanced
  const ExpressionPlant p("0.8*sin(z1) + 0.3*z2^2 + u1", "sin(0.1*_pi*t)");
  const double z[3] = {0.5, -2.0, 3.0}, u[2] = {0.25, 0.0};
  EXPECT_DOUBLE_EQ(p.F(z, 0.0, u), 0.8 * std::sin(0.5) + 0.3 * 4.0 + 0.25);
  EXPECT_DOUBLE_EQ(p.D(5.0, z), std::sin(0.5 * M_PI));
}

// A plant that is not finite at run time ends the rollout as diverged, with the time.
TEST(ExpressionPlant, NonFiniteValueIsADivergenceWithItsTime) {
  const ControllerConfig config = MakeControllerConfig(ControllerPreset::kDefault);
  Scenario s;
  s.plant = std::make_shared<ExpressionPlant>("t > 0.5 ? sqrt(-1) : z1 + z2^2 + z3", "0");
  RolloutWorkspace ws(config);
  const RolloutResult r = Simulate(config, s, &ws);
  ASSERT_TRUE(r.diverged());
  EXPECT_NEAR(r.diverged_time, 0.5, 2e-3);
  EXPECT_TRUE(std::isfinite(r.metrics.tracking_rmse));
  EXPECT_NE(r.reason.find("non-finite"), std::string::npos) << r.reason;
}

// A T1 model with two triangular MFs per input interpolates multilinearly, so it represents a multilinear F
// exactly inside its centre box: as a model plant it gives the formula plant's closed loop (here under the
// kinematic baseline law on a line, the states staying inside the box) to rounding, reports no extrapolation,
// and clamps outside the box.
TEST(ModelPlant, ExactModelGivesTheFormulaPlantsClosedLoop) {
  auto f = [](double z1, double z2, double z3) { return 0.5 * z1 - 0.3 * z3 + 0.2 * z1 * z2; };
  FlsModel model = FlsModel::MakeGrid(FlsType::kT1, {"z1", "z2", "z3"}, {{-3, 3}, {-3, 3}, {-3, 3}}, {2, 2, 2}, 1.0, 1.0);
  int rule = 0;
  for (double a : {-3.0, 3.0}) {
    for (double b : {-3.0, 3.0}) {
      for (double c : {-3.0, 3.0}) model.upper_rules[rule] = model.lower_rules[rule] = f(a, b, c), ++rule;
    }
  }
  std::string why;
  ASSERT_TRUE(model.IsValid(&why)) << why;
  Scenario formula;
  formula.plant = std::make_shared<ExpressionPlant>("0.5*z1 - 0.3*z3 + 0.2*z1*z2", "0");
  formula.reference = std::make_shared<LinePath>(0.5, 0.1, -2.0, 0.0);
  formula.t_final = 8.0;
  formula.initial_error[2] = 0.3;
  Scenario fls = formula;
  fls.plant = std::make_shared<ModelPlant>(model, "exact.json");
  KinematicController controller;
  LoopWorkspace ws;
  Trajectory a, b;
  const RolloutResult ra = Simulate(&controller, formula, &ws, &a);
  const RolloutResult rb = Simulate(&controller, fls, &ws, &b);
  ASSERT_FALSE(ra.diverged()) << ra.reason;
  ASSERT_FALSE(rb.diverged()) << rb.reason;
  double worst = 0.0, box = 0.0;
  for (size_t k = 0; k < a.rows.size(); ++k) {
    for (int i = 0; i < 3; ++i) {
      worst = std::max(worst, std::fabs(a.rows[k].e[i] - b.rows[k].e[i]));
      box = std::max(box, std::fabs(a.rows[k].z[i]));
    }
  }
  EXPECT_LT(box, 3.0);  // the run stays inside the model's box...
  EXPECT_LT(worst, 1e-12);
  EXPECT_EQ(rb.model_extrapolation, 0.0);  // ...and the plant saw no clamped input
  // Outside the box the model clamps: F at the nearest point of the box.
  const UnknownDynamics& plant = *fls.plant;
  const double z[3] = {5.0, 1.0, -4.0}, u[2] = {0.0, 0.0};
  plant.ResetStatistics();
  EXPECT_NEAR(plant.F(z, 0.0, u), f(3.0, 1.0, -3.0), 1e-12);
  EXPECT_EQ(plant.ExtrapolationFraction(), 1.0);
}

// Identified from the committed variance-0 log (2 039 samples of the case-study plant, open loop, states within
// about [-1.7, 2.1]) and used as the plant of the case study, the model does NOT reproduce the true closed
// loop: zd3 grows like 0.32 e^t (7e3 at 10 s), far past the log, where the clamped model loses the unstable z3
// mode of F = z1 + z2^2 + z3. The measurement, stated in docs/scenarios.md: tracking RMSE about 0.6-0.75
// against the truth's 1.006, with more than half of the plant evaluations clamped.
TEST(ModelPlant, CaseStudyLeavesTheLoggedRegion) {
  const IdentLog log = ReadIdentLog(std::string(T3TUNE_SOURCE_DIR) + "/datasets/case_study_var0.csv");
  IdentifyOptions o;
  o.type = FlsType::kT1;
  o.inputs = {"z1", "z2", "z3", "t"};
  o.mfs = {2, 3, 2, 4};
  IdentifySummary summary;
  const FlsModel model = Identify(log, o, &summary);
  const ControllerConfig config = MakeControllerConfig(ControllerPreset::kDefault);
  RolloutWorkspace ws(config);
  Scenario truth, identified;
  identified.plant = std::make_shared<ModelPlant>(model, "case_study_var0.json");
  const RolloutResult rt = Simulate(config, truth, &ws);
  const RolloutResult rm = Simulate(config, identified, &ws);
  ASSERT_FALSE(rm.diverged()) << rm.reason;
  const double ratio = rm.metrics.tracking_rmse / rt.metrics.tracking_rmse;
  EXPECT_GT(ratio, 0.55) << rm.metrics.tracking_rmse;
  EXPECT_LT(ratio, 0.80) << rm.metrics.tracking_rmse;
  EXPECT_GT(rm.model_extrapolation, 0.5);
}

// The intent of "a model identified from a log reproduces the true closed loop", where a log can cover the
// loop: a robot with F = 0.5 z2^2 - 0.3 tanh(z3) (d = 0) tracking a lane change (along it z2 = tan(theta) stays in
// [0, 0.5] and z3 = y in [0.14, 0.87]). A noise-free log of short open-loop experiments over |z| < ~1.5 (what
// generate-log writes), a first-order T1 model on (z2, z3) with 4 x 4 MFs identified from it, and that model as
// the plant of the default controller's closed loop: no input outside the model's range, F within 0.01 RMS
// along the true closed loop, and the tracking RMSE within 5 % of the formula plant's (measured: 0.3652 vs
// 0.3777). The tracking error of a path is driven by F itself, so it moves with the model's error: constant
// consequents with 5 x 5 MFs (F error 0.031 RMS) give 0.345, 9 % low.
TEST(ModelPlant, IdentifiedModelReproducesTheClosedLoopTheLogCovers) {
  DatasetOptions g;
  g.measurement_noise_variance = 0.0;
  g.seed = 7;
  RobotDynamics robot;
  robot.F = [](const double* z) { return 0.5 * z[1] * z[1] - 0.3 * std::tanh(z[2]); };
  robot.d = [](double) { return 0.0; };
  const IdentLog log = ParseIdentLog(FormatCsv(GenerateDataset(g, robot)), "lane robot log");
  IdentifyOptions o;
  o.type = FlsType::kT1;
  o.inputs = {"z2", "z3"};
  o.mfs = {4, 4};
  o.consequents = ConsequentOrder::kFirstOrder;
  IdentifySummary summary;
  const FlsModel model = Identify(log, o, &summary);
  const ControllerConfig config = MakeControllerConfig(ControllerPreset::kDefault);
  RolloutWorkspace ws(config);
  Scenario truth;
  truth.plant = std::make_shared<ExpressionPlant>("0.5*z2^2 - 0.3*tanh(z3)", "0");
  truth.reference = std::make_shared<LaneChangePath>(1.0, 1.0, 1.0, 5.0, 0.0, 0.0);
  truth.initial_error[0] = 0.2;
  truth.initial_error[2] = 0.3;
  Scenario identified = truth;
  identified.plant = std::make_shared<ModelPlant>(model, "lane_robot.json");
  Trajectory path;
  const RolloutResult rt = Simulate(config, truth, &ws, &path);
  const RolloutResult rm = Simulate(config, identified, &ws);
  ASSERT_FALSE(rt.diverged()) << rt.reason;
  ASSERT_FALSE(rm.diverged()) << rm.reason;
  double squared = 0.0;
  const double u[2] = {0.0, 0.0};
  for (const TrajectoryRow& row : path.rows) {
    const double error = identified.plant->F(row.z, row.t, u) - truth.plant->F(row.z, row.t, u);
    squared += error * error;
  }
  EXPECT_LT(std::sqrt(squared / static_cast<double>(path.rows.size())), 0.01);
  EXPECT_EQ(rm.model_extrapolation, 0.0);
  EXPECT_NEAR(rm.metrics.tracking_rmse / rt.metrics.tracking_rmse, 1.0, 0.05)
      << rm.metrics.tracking_rmse << " vs " << rt.metrics.tracking_rmse;
}

// A controller of one's own through the interface: constant inputs, with a first-order actuator lag, on the
// zero plant. e1' = a1 - ud1 with a1 = c (1 - e^{-t/tau}), so e1(t) = e1(0) + c (t - tau (1 - e^{-t/tau})) - zd1(t).
class ConstantController final : public Controller {
 public:
  ConstantController(double u1, double u2) : u_{u1, u2} {}
  void Reset() override { steps_ = 0; }
  ControllerOutput Step(const ControllerInput&) override {
    ++steps_;
    ControllerOutput o;
    o.u[0] = u_[0];
    o.u[1] = u_[1];
    return o;
  }
  std::unique_ptr<Controller> Clone() const override { return std::make_unique<ConstantController>(u_[0], u_[1]); }
  int steps_ = 0;

 private:
  double u_[2];
};

TEST(ClosedLoop, CustomControllerWithActuatorLagFollowsTheFirstOrderResponse) {
  Scenario s;
  s.plant = std::make_shared<BuiltinPlant>(ChainedPlant{PlantFunction::kZero, Disturbance::kZero});
  s.actuator_time_constant[0] = 0.05;
  s.actuator_time_constant[1] = 0.2;
  s.t_final = 2.0;
  ConstantController c(0.8, -0.4);
  LoopWorkspace ws;
  Trajectory traj;
  const RolloutResult r = Simulate(&c, s, &ws, &traj);
  ASSERT_FALSE(r.diverged());
  EXPECT_EQ(c.steps_, s.NumSteps() + 1);
  double worst = 0.0;
  for (const TrajectoryRow& row : traj.rows) {
    const double t = row.t;
    const double e1 = 1.0 + 0.8 * (t - 0.05 * (1.0 - std::exp(-t / 0.05))) - CaseStudyReference::Z1d(t);
    const double e2 = 0.0 - 0.4 * (t - 0.2 * (1.0 - std::exp(-t / 0.2))) - CaseStudyReference::Z2d(t);
    worst = std::max({worst, std::fabs(row.e[0] - e1), std::fabs(row.e[1] - e2)});
  }
  EXPECT_LT(worst, 1e-10);
  // Without the lag the same inputs act at once: e1 = 1 + 0.8 t - zd1 (a different trajectory).
  s.actuator_time_constant[0] = s.actuator_time_constant[1] = 0.0;
  Simulate(&c, s, &ws, &traj);
  EXPECT_NEAR(traj.rows.back().e[0], 1.0 + 0.8 * 2.0 - CaseStudyReference::Z1d(2.0), 1e-12);
}

// A start given as a pose goes through the reference's chart; e(0) is measured from the reference's start.
TEST(ClosedLoop, InitialPoseAndStateGiveTheInitialError) {
  Scenario s;
  s.reference = std::make_shared<LaneChangePath>(1.0, 1.0, 1.0, 5.0, 0.0, 0.0);
  std::string why;
  ASSERT_TRUE(s.SetInitialPose({-0.5, 0.3, 0.2}, &why)) << why;
  const std::array<double, 3> e0 = s.InitialError();
  const ReferenceSample r0 = s.reference->Sample(0.0, nullptr, *s.plant);
  EXPECT_DOUBLE_EQ(e0[0], -0.5 - r0.zd[0]);
  EXPECT_DOUBLE_EQ(e0[1], std::tan(0.2) - r0.zd[1]);
  EXPECT_DOUBLE_EQ(e0[2], 0.3 - r0.zd[2]);
  EXPECT_FALSE(s.SetInitialPose({0.0, 0.0, 1.6}, &why));  // outside the x-chart
}

// Steering so hard that theta reaches pi/2 leaves the x-chart: a diverged status with the reason, not a NaN.
TEST(ClosedLoop, LeavingTheChartIsADivergence) {
  Scenario s;
  s.plant = std::make_shared<BuiltinPlant>(ChainedPlant{PlantFunction::kZero, Disturbance::kZero});
  s.reference = std::make_shared<LinePath>(1.0, 0.0, 0.0, 0.0);
  s.SetInitialState({0.0, 0.0, 0.0});
  ConstantController c(1.0, 400.0);  // z2 = tan(theta) = 400 t
  LoopWorkspace ws;
  const RolloutResult r = Simulate(&c, s, &ws);
  ASSERT_TRUE(r.diverged());
  EXPECT_NE(r.reason.find("left the chart's domain |theta| < pi/2 (x-chart)"), std::string::npos) << r.reason;
  EXPECT_NEAR(r.diverged_time, 2.5, 2e-3);  // |z2| = 1000 at t = 2.5 s
}

// Every kind written by ScenarioToJson reads back to the same JSON (what tuned.json carries).
TEST(SimConfig, ScenarioJsonRoundTripsForEveryKind) {
  const std::string blocks[] = {
      "plant: mild\n  disturbance: zero",
      "plant: {kind: expression, F: 'z1 + 0.5*z2^2', d: 'sin(t)'}\n  reference: {kind: lane_change, speed: 1.5, "
      "width: 2, length: 1.2, x_change: 6, start: [0, 0.5]}\n  initial_state: [0.1, 0, 0.2]",
      "reference: {kind: circle, speed: 1, radius: 2, centre: [1, 1], start_angle: 0.5, direction: cw}\n"
      "  initial_pose: {x: 1.2, y: -1, theta: 0.4}\n  actuator_time_constant: [0.05, 0.1]",
      "reference: {kind: sinusoid, speed: 1, amplitude: 0.3, wavelength: 5}",
      "reference: {kind: line, speed: 0.5, angle: 0.3}",
  };
  for (const std::string& b : blocks) {
    const SimConfig c = ParseSimConfig("scenario:\n  " + b + "\n", "c.yaml", "");
    const nlohmann::json j = ScenarioToJson(c.scenario);
    const SimConfig back = ParseSimConfig(nlohmann::json{{"scenario", j}}.dump(), "back.yaml", "");
    EXPECT_EQ(ScenarioToJson(back.scenario), j) << b;
  }
}

}  // namespace
}  // namespace t3tune
