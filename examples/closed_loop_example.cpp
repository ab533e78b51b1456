// The exported controller on the robot, simulated: the generated C step (case_study.c, written by
// `t3tune export` at build time and compiled as C99) closes the loop around the simulator's plant of the case
// study, and the library's rollout of the same parameter file runs beside it for comparison.
//
//   cmake --build build --target closed_loop_example && build/examples/closed_loop_example
#include <cmath>
#include <cstdio>

#include "case_study.h"  // generated: case_study_init, case_study_step, case_study_state, ...
#include "t3tune/deploy/parameter_file.hpp"
#include "t3tune/dynamics/builtin_plant.hpp"
#include "t3tune/sim/error_dynamics.hpp"
#include "t3tune/sim/metrics.hpp"
#include "t3tune/sim/rk4.hpp"
#include "t3tune/sim/rollout.hpp"

int main() {
  using namespace t3tune;
  const ControllerConfig config = LoadParameterFile(T3TUNE_EXAMPLE_PARAMS);  // what the C code was made from
  const Scenario scenario;                                                   // the case study, T = 10 s
  const UnknownDynamics& plant = *scenario.plant;
  const ErrorDynamics dynamics(plant, *scenario.reference);

  // The deployed controller: one state, initialised once, stepped every Ts with the measurement and reference.
  case_study_state state;
  case_study_init(&state);
  MetricsAccumulator metrics(scenario.ts);
  double x[kCaseStudyLoopSize] = {scenario.initial_error[0], scenario.initial_error[1], scenario.initial_error[2], 0.0};
  for (int k = 0; k <= scenario.NumSteps(); ++k) {
    const double t = k * scenario.ts;
    const ReferenceSample r = CaseStudyReferencePtr()->Sample(t, &x[3], plant);
    const case_study_reference ref = {{r.zd[0], r.zd[1], r.zd[2]}, {r.zd_dot[0], r.zd_dot[1], r.zd_dot[2]},
                                      {r.ud[0], r.ud[1]},         {r.ud_dot[0], r.ud_dot[1]}};
    const double z[3] = {r.zd[0] + x[0], r.zd[1] + x[1], r.zd[2] + x[2]};  // no measurement noise here
    double u[2];
    case_study_output parts;
    case_study_step(&state, t, z, &ref, u, &parts);
    metrics.AddSample(x, parts.fhat, dynamics.Delta(t, r.zd, x, u) + dynamics.Disturbance(t, r.zd, x));
    if (k == scenario.NumSteps()) break;
    metrics.AddInput(u, parts.saturated != 0);
    auto rhs = [&](double tt, const double* xx, double* dx) { dynamics(tt, xx, u, 0.0, dx); };
    Rk4Step<kCaseStudyLoopSize>(rhs, t, scenario.ts, x);
  }
  const RolloutMetrics c = metrics.Finish();

  RolloutWorkspace ws(config);
  const RolloutMetrics lib = Simulate(config, scenario, &ws).metrics;
  std::printf("closed loop, case study, T = %g s, Ts = %g s (%d steps)\n", scenario.t_final, case_study_TS,
              scenario.NumSteps());
  std::printf("  generated C : tracking RMSE %.12f  estimation RMSE %.12f  energy %.9f  final |e| %.9f\n",
              c.tracking_rmse, c.estimation_rmse, c.energy, c.final_error);
  std::printf("  library     : tracking RMSE %.12f  estimation RMSE %.12f  energy %.9f  final |e| %.9f\n",
              lib.tracking_rmse, lib.estimation_rmse, lib.energy, lib.final_error);
  std::printf("  |difference| of tracking RMSE: %.3g\n", std::fabs(c.tracking_rmse - lib.tracking_rmse));
  return std::fabs(c.tracking_rmse - lib.tracking_rmse) <= 1e-9 ? 0 : 1;
}
