// The oracle benchmark: a controller that is GIVEN the true Delta = F(z) - F(zd) + d (OracleController is built
// with the scenario's true plant and reference and evaluates them at the measured state; not deployable), under
// the same constraints as the project's controller (|u_i| <= u_max, inputs held over Ts, the simulator's RK4 with
// step dt: it runs through Simulate(Controller*, ...)). It defines the tracking limit the tuned controller is
// compared with.
//
// Why e = 0 is not reachable: d enters e3' but not z3d', so with e = 0 and u = ud, e3' = d != 0. Holding e3'
// at 0 with the inputs at their reference needs h(e) = Delta(e) + e2 u1d = 0; for the case study (F = z1 +
// z2^2 + z3, zd2 -> 1/2, u1d -> 0) that is e1 + e2 (1 + e2) + e3 = -d, whose smallest solution is close to
// e = -(d/3)(1, 1, 1) (the linearisation's), |e| = |d| / sqrt 3 (an RMS of 0.45 over [2, 10] s).
//
// The oracle tracks a target e*(t) on that manifold with the Sontag law of the project's optimal part on the
// shifted error e - e* and the exact drift [-e1*', -e2*', Delta + e2 u1d - e3*'] (P, q0, b_reg of `gains`):
//   kZero       e* = 0 (what the project's controller aims at);
//   kSpread     e* = -(d/3)(1, 1, 1);
//   kMinNorm    e* = the minimum-norm solution of h(e) = 0 (Gauss-Newton from 0 to convergence, Jacobian of
//               the true plant): exactly on the manifold, following zd2, u1d and the e2^2 term of F.
// e*' is a central difference of e* over dt.
//
//   OracleOptions o;  o.target = OracleTarget::kMinNorm;
//   OracleResult r = RunOracle(Scenario(), o);   // r.metrics.tracking_rmse, r.tracking_rmse_late
//   OracleController c(scenario, o);  Simulate(&c, scenario, &loop_workspace);   // or as any Controller
#pragma once

#include <memory>
#include <string>

#include "t3tune/control/controller_gains.hpp"
#include "t3tune/control/controller_interface.hpp"
#include "t3tune/dynamics/plant.hpp"
#include "t3tune/dynamics/reference.hpp"
#include "t3tune/sim/metrics.hpp"
#include "t3tune/sim/scenario.hpp"

namespace t3tune {

enum class OracleTarget { kZero, kSpread, kMinNorm };
const char* OracleTargetToString(OracleTarget t);  // "zero", "spread", "min_norm"

struct OracleOptions {
  OracleTarget target = OracleTarget::kMinNorm;
  ControllerGains gains;    // l11..l33, q0, b_reg are used (the default preset's by default)
  double u_max = 10.0;
  double late_from = 2.0;   // [s] start of the late window of tracking_rmse_late
};

struct OracleResult {
  bool diverged = false;
  double diverged_time = 0.0;
  RolloutMetrics metrics;          // the project's metrics (estimation_rmse is 0: the oracle knows Delta)
  double tracking_rmse_late = 0.0; // over t >= late_from
  double target_rmse_late = 0.0;   // RMS of |e*| over t >= late_from (what perfect target tracking would give)
};

// The best oracle found: target kMinNorm, q0 = 1000, L = diag(2, 1, 10) (P = diag(4, 1, 100)), the lowest
// tracking RMSE of a 72-point grid q0 in {1, 10, 100, 1000} x l11 in {0.5, 2} x l22 in {1, 5, 20} x
// l33 in {1, 3, 10} on the case study (0.789, total variation of u 20: no chattering).
OracleOptions BestOracleOptions();

// e*(t) of `target` for the plant at time t, the reference at zd, ud (following the plant: Delta = F(z) - F(zd);
// else Delta = F(z)).
void OracleTargetAt(OracleTarget target, const UnknownDynamics& plant, bool follows_plant, double t,
                    const double* zd, const double* ud, double* e_star);

class OracleController final : public Controller {
 public:
  OracleController(const Scenario& scenario, const OracleOptions& options);
  void Reset() override;
  ControllerOutput Step(const ControllerInput& in) override;
  std::unique_ptr<Controller> Clone() const override;
  // RMS of |e*| over the steps at t >= late_from since Reset.
  double TargetRmsLate() const;

 private:
  Scenario scenario_;
  OracleOptions options_;
  std::unique_ptr<UnknownDynamics> plant_;  // this controller's copy of the true plant
  double u_prev_[2] = {0.0, 0.0};
  bool started_ = false;
  double target_sum_ = 0.0;
  long target_n_ = 0;
};

// The scenario's plant, initial error, noise and sampling; Ts must equal the scenario's (the oracle holds u
// over it). Throws std::invalid_argument for an invalid scenario.
OracleResult RunOracle(const Scenario& scenario, const OracleOptions& options);

}  // namespace t3tune
