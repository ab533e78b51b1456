#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "t3tune/core/csv_table.hpp"
#include "t3tune/sim/rollout.hpp"

namespace t3tune {
namespace {

void Print(const char* name, const RolloutResult& r) {
  const RolloutMetrics& m = r.metrics;
  std::printf("  %-8s %-8s tracking_rmse %.4f  estimation_rmse %.4f  energy %.4g  peak_u %.4g  saturated %.2f %%  "
              "total_variation %.4g  final_error %.4g %s\n",
              name, RolloutStatusToString(r.status), m.tracking_rmse, m.estimation_rmse, m.energy, m.peak_u,
              100.0 * m.saturated_fraction, m.total_variation, m.final_error, r.reason.c_str());
}

// The acceptance numbers: the default preset on the case study (T = 10 s, no noise) is not diverged,
// tracks with RMSE <= 1.3 (the disturbance floor is ~0.7), saturates <= 5 % of the time and does not chatter.
// The paper preset's numbers are printed beside it, whatever they are.
TEST(ClosedLoop, DefaultPresetMeetsTheCaseStudyTargets) {
  const Scenario scenario;
  const ControllerConfig def = MakeControllerConfig(ControllerPreset::kDefault);
  const ControllerConfig paper = MakeControllerConfig(ControllerPreset::kPaper);
  RolloutWorkspace ws_def(def), ws_paper(paper);
  const RolloutResult r = Simulate(def, scenario, &ws_def);
  const RolloutResult p = Simulate(paper, scenario, &ws_paper);
  std::printf("Case study, T = 10 s, no noise, RK4 dt = Ts = 1e-3:\n");
  Print("default", r);
  Print("paper", p);
  EXPECT_FALSE(r.diverged()) << r.reason;
  EXPECT_LE(r.metrics.tracking_rmse, 1.3);
  EXPECT_GE(r.metrics.tracking_rmse, 0.7);  // below the floor would mean the metric or the plant is wrong
  EXPECT_LE(r.metrics.saturated_fraction, 0.05);
  // No chattering: |u| changes by less than 100 in total over 10^4 periods (a relay of amplitude 0.1 would
  // already give ~2000).
  EXPECT_LT(r.metrics.total_variation, 100.0);
  EXPECT_EQ(r.metrics.samples, 10001);
  // The paper preset must at least report finite numbers, diverged or not.
  EXPECT_TRUE(std::isfinite(p.metrics.tracking_rmse));
  EXPECT_TRUE(std::isfinite(p.metrics.energy));
}

// Both integrators solve the same closed loop: the metrics agree closely (CVODE is adaptive, RK4 fixed).
TEST(ClosedLoop, CvodeAndRk4GiveTheSameRollout) {
  Scenario s;
  s.t_final = 3.0;
  const ControllerConfig c = MakeControllerConfig(ControllerPreset::kDefault);
  RolloutWorkspace ws(c);
  const RolloutResult a = Simulate(c, s, &ws);
  s.integrator = Integrator::kCvode;
  const RolloutResult b = Simulate(c, s, &ws);
  ASSERT_FALSE(a.diverged() || b.diverged()) << a.reason << b.reason;
  EXPECT_NEAR(a.metrics.tracking_rmse, b.metrics.tracking_rmse, 1e-7);
  EXPECT_NEAR(a.metrics.final_error, b.metrics.final_error, 1e-7);
  EXPECT_NEAR(a.metrics.energy / b.metrics.energy, 1.0, 1e-7);
  EXPECT_EQ(a.rhs_evaluations, 4 * 3000);
}

std::string RunBytes(const ControllerConfig& c, const Scenario& s) {
  RolloutWorkspace ws(c);
  Trajectory tr;
  Simulate(c, s, &ws, &tr);
  return FormatCsv(TrajectoryToCsv(tr));
}

TEST(ClosedLoop, SameSeedSameBytesDifferentSeedDiffers) {
  Scenario s;
  s.t_final = 1.0;
  s.process_noise_variance = 0.05;
  s.measurement_noise_variance = 0.01;
  const ControllerConfig c = MakeControllerConfig(ControllerPreset::kDefault);
  const std::string a = RunBytes(c, s), b = RunBytes(c, s);
  EXPECT_EQ(a, b);
  Scenario s2 = s;
  s2.measurement_seed = 99;
  EXPECT_NE(RunBytes(c, s2), a);
  Scenario s3 = s;
  s3.process_seed = 98;
  EXPECT_NE(RunBytes(c, s3), a);
  // A workspace reused after another rollout gives the same bytes as a fresh one.
  RolloutWorkspace ws(c);
  Trajectory tr;
  Simulate(c, s2, &ws, &tr);
  Simulate(c, s, &ws, &tr);
  EXPECT_EQ(FormatCsv(TrajectoryToCsv(tr)), a);
  // The same for CVODE, whose stepper keeps step-size history inside a run.
  s.integrator = s2.integrator = Integrator::kCvode;
  const std::string fresh = RunBytes(c, s);
  Simulate(c, s2, &ws, &tr);
  Simulate(c, s, &ws, &tr);
  EXPECT_EQ(FormatCsv(TrajectoryToCsv(tr)), fresh);
}

// A rollout that blows up is a status with finite metrics, never an exception or a NaN.
TEST(ClosedLoop, DivergenceIsAStatus) {
  Scenario s;
  s.t_final = 10.0;
  ControllerConfig c = MakeControllerConfig(ControllerPreset::kDefault);
  c.parts.optimal = c.parts.compensator = false;  // open loop: z3e grows like e^t
  s.divergence_bound = 100.0;
  RolloutWorkspace ws(c);
  const RolloutResult r = Simulate(c, s, &ws);
  EXPECT_TRUE(r.diverged());
  EXPECT_NE(r.reason.find("above the bound"), std::string::npos) << r.reason;
  EXPECT_GT(r.diverged_time, 0.0);
  EXPECT_LT(r.diverged_time, 10.0);
  EXPECT_TRUE(std::isfinite(r.metrics.tracking_rmse));
  EXPECT_TRUE(std::isfinite(r.metrics.estimation_rmse));
  EXPECT_TRUE(std::isfinite(r.metrics.energy));
  s.integrator = Integrator::kCvode;
  const RolloutResult rc = Simulate(c, s, &ws);
  EXPECT_TRUE(rc.diverged());
  EXPECT_NEAR(rc.diverged_time, r.diverged_time, 2e-3);
}

TEST(ClosedLoop, TrajectoryHasTheSpecColumns) {
  Scenario s;
  s.t_final = 0.01;
  const ControllerConfig c;
  RolloutWorkspace ws(c);
  Trajectory tr;
  Simulate(c, s, &ws, &tr);
  const CsvTable t = TrajectoryToCsv(tr);
  for (const char* name : {"t", "z1", "z2", "z3", "zd1", "zd2", "zd3", "e1", "e2", "e3", "u1", "u2", "u1_ff", "u2_ff",
                           "u1_op", "u2_op", "u1_c", "u2_c", "sigma1", "Fhat", "F_true"}) {
    EXPECT_GE(t.FindColumn(name), 0) << name;
  }
  ASSERT_EQ(t.NumRows(), 11u);
  const std::vector<double>& e1 = t.Column("e1", "");
  EXPECT_EQ(e1[0], 1.0);
  EXPECT_EQ(t.Column("F_true", "")[0], 2.0);  // Delta(0) = e1 + e2 (2 zd2 + e2) + e3 + d(0) = 2
  s.t_final = -1.0;
  EXPECT_THROW(Simulate(c, s, &ws), std::invalid_argument);
}

// The tuner's pattern: rollouts in OpenMP threads, one workspace per thread, identical to the serial results.
TEST(ClosedLoop, ParallelRolloutsMatchSerial) {
  const ControllerConfig c = MakeControllerConfig(ControllerPreset::kDefault);
  std::vector<Scenario> scenarios(6);
  for (size_t i = 0; i < scenarios.size(); ++i) {
    scenarios[i].t_final = 0.5;
    scenarios[i].measurement_noise_variance = 0.01;
    scenarios[i].measurement_seed = 100 + i;
    scenarios[i].integrator = i % 2 == 0 ? Integrator::kRk4 : Integrator::kCvode;
  }
  std::vector<double> serial(scenarios.size()), parallel(scenarios.size());
  {
    RolloutWorkspace ws(c);
    for (size_t i = 0; i < scenarios.size(); ++i) serial[i] = Simulate(c, scenarios[i], &ws).metrics.tracking_rmse;
  }
#ifdef _OPENMP
#pragma omp parallel num_threads(2)
#endif
  {
    RolloutWorkspace ws(c);
#ifdef _OPENMP
#pragma omp for schedule(dynamic, 1)
#endif
    for (int i = 0; i < static_cast<int>(scenarios.size()); ++i) {
      parallel[static_cast<size_t>(i)] = Simulate(c, scenarios[static_cast<size_t>(i)], &ws).metrics.tracking_rmse;
    }
  }
  EXPECT_EQ(serial, parallel);
  EXPECT_NE(serial[0], serial[2]);  // the seeds matter
}

// A workspace sized for one estimator structure is refused for another (T2 has 1 level, T3 6).
TEST(ClosedLoop, WorkspaceMustFitTheEstimator) {
  ControllerConfig t3;
  ControllerConfig t2;
  t2.SetEstimatorModel(DefaultEstimatorModel(FlsType::kT2));
  RolloutWorkspace ws(t2);
  Scenario s;
  s.t_final = 0.01;
  EXPECT_THROW(Simulate(t3, s, &ws), std::invalid_argument);
  EXPECT_NO_THROW(Simulate(t2, s, &ws));
}

}  // namespace
}  // namespace t3tune
