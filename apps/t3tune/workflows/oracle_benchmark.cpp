#include "workflows/oracle_benchmark.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "t3tune/sim/rollout.hpp"
#include "t3tune/sim/trajectory.hpp"

namespace t3tune {
namespace {

// Delta at zd + e (what the simulator's error dynamics use, sim/error_dynamics.hpp), plus d.
double TrueDelta(const UnknownDynamics& plant, bool follows_plant, double t, const double* zd, const double* e,
                 const double* u) {
  const double z[3] = {zd[0] + e[0], zd[1] + e[1], zd[2] + e[2]};
  const double delta = follows_plant ? plant.FDifference(zd, e, t, u) : plant.F(z, t, u);
  return delta + plant.D(t, z);
}

}  // namespace

const char* OracleTargetToString(OracleTarget t) {
  switch (t) {
    case OracleTarget::kZero: return "zero";
    case OracleTarget::kSpread: return "spread";
    case OracleTarget::kMinNorm: return "min_norm";
  }
  return "?";
}

OracleOptions BestOracleOptions() {
  OracleOptions o;
  o.target = OracleTarget::kMinNorm;
  o.gains.Set(GainId::kQ0, 1000.0);
  o.gains.Set(GainId::kL11, 2.0);
  o.gains.Set(GainId::kL22, 1.0);
  o.gains.Set(GainId::kL33, 10.0);
  return o;
}

void OracleTargetAt(OracleTarget target, const UnknownDynamics& plant, bool follows_plant, double t,
                    const double* zd, const double* ud, double* e_star) {
  e_star[0] = e_star[1] = e_star[2] = 0.0;
  if (target == OracleTarget::kZero) return;
  if (target == OracleTarget::kSpread) {
    const double d = plant.D(t, zd);
    e_star[0] = e_star[1] = e_star[2] = -d / 3.0;
    return;
  }
  // h(e) = Delta(e) + d + e2 ud1: e3' with the inputs at their reference.
  auto h = [&](const double* e) { return TrueDelta(plant, follows_plant, t, zd, e, ud) + e[1] * ud[0]; };
  // Minimum-norm Gauss-Newton on h(e) = 0 from e = 0: e <- J^T (J e - h(e)) / |J|^2 (central-difference J);
  // its fixed points satisfy h = 0 and e parallel to grad h (the Lagrange condition). Linear convergence.
  for (int it = 0; it < 100; ++it) {
    const double h0 = h(e_star);
    double jac[3], jj = 0.0, je = 0.0;
    for (int i = 0; i < 3; ++i) {
      double ep[3] = {e_star[0], e_star[1], e_star[2]}, em[3] = {e_star[0], e_star[1], e_star[2]};
      const double step = 1e-6 * (1.0 + std::fabs(e_star[i]));
      ep[i] += step;
      em[i] -= step;
      jac[i] = (h(ep) - h(em)) / (2.0 * step);
      jj += jac[i] * jac[i];
      je += jac[i] * e_star[i];
    }
    if (!(jj > 1e-12)) return;
    double change = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double next = jac[i] * (je - h0) / jj;
      change = std::max(change, std::fabs(next - e_star[i]));
      e_star[i] = next;
    }
    if (change < 1e-13) break;
  }
}

OracleController::OracleController(const Scenario& scenario, const OracleOptions& options)
    : scenario_(scenario), options_(options), plant_(scenario.plant->Clone()) {}

void OracleController::Reset() {
  u_prev_[0] = u_prev_[1] = 0.0;
  started_ = false;
  target_sum_ = 0.0;
  target_n_ = 0;
}

std::unique_ptr<Controller> OracleController::Clone() const {
  return std::make_unique<OracleController>(scenario_, options_);
}

double OracleController::TargetRmsLate() const {
  return target_n_ > 0 ? std::sqrt(target_sum_ / static_cast<double>(target_n_)) : 0.0;
}

ControllerOutput OracleController::Step(const ControllerInput& in) {
  const ReferenceTrajectory& reference = *scenario_.reference;
  const bool follows = reference.FollowsPlant();
  const ReferenceSample& ref = in.ref;
  ControllerOutput out;
  double e[3];
  for (int i = 0; i < 3; ++i) out.e[i] = e[i] = in.z[i] - ref.zd[i];
  const double u_now[2] = {started_ ? u_prev_[0] : ref.ud[0], started_ ? u_prev_[1] : ref.ud[1]};
  const double delta = TrueDelta(*plant_, follows, in.t, ref.zd, e, u_now);
  out.fhat = delta;

  // The target and its derivative (central difference over the integration step; the reference's own state,
  // the case study's zd3, is taken as constant over it: F(zd + e) - F(zd) of the case study does not read zd3).
  const double h = scenario_.dt;
  double es[3], es_next[3], es_prev[3];
  OracleTargetAt(options_.target, *plant_, follows, in.t, ref.zd, ref.ud, es);
  double s[kMaxReferenceStates] = {0.0};
  if (reference.NumStates() == 1) s[0] = ref.zd[2];
  double zd_shift[3], ud_shift[2];
  reference.Kinematics(in.t + h, s, zd_shift, ud_shift);
  OracleTargetAt(options_.target, *plant_, follows, in.t + h, zd_shift, ud_shift, es_next);
  reference.Kinematics(std::max(in.t - h, 0.0), s, zd_shift, ud_shift);
  OracleTargetAt(options_.target, *plant_, follows, std::max(in.t - h, 0.0), zd_shift, ud_shift, es_prev);
  double es_dot[3];
  const double span = in.t + h - std::max(in.t - h, 0.0);
  for (int i = 0; i < 3; ++i) es_dot[i] = (es_next[i] - es_prev[i]) / span;
  if (in.t >= options_.late_from - 1e-12) {
    target_sum_ += es[0] * es[0] + es[1] * es[1] + es[2] * es[2];
    ++target_n_;
  }

  // Sontag's law on s = e - e*: s' = f + g v with f = [-e1*', -e2*', Delta + e2 ud1 - e3*'],
  // g = [[1, 0], [0, 1], [z2, 0]]; V = 1/2 s^T P s, P = L L^T; a = (Ps) . f, b = (Ps)^T g.
  const ControllerGains& g = options_.gains;
  const double l11 = g[GainId::kL11], l21 = g[GainId::kL21], l22 = g[GainId::kL22];
  const double l31 = g[GainId::kL31], l32 = g[GainId::kL32], l33 = g[GainId::kL33];
  const double s1 = e[0] - es[0], s2 = e[1] - es[1], s3 = e[2] - es[2];
  const double y1 = l11 * s1 + l21 * s2 + l31 * s3, y2 = l22 * s2 + l32 * s3, y3 = l33 * s3;
  const double p1 = l11 * y1, p2 = l21 * y1 + l22 * y2, p3 = l31 * y1 + l32 * y2 + l33 * y3;
  const double z2 = in.z[1];
  const double a = -p1 * es_dot[0] - p2 * es_dot[1] + p3 * (delta + e[1] * ref.ud[0] - es_dot[2]);
  const double b1 = p1 + z2 * p3, b2 = p2, bb = b1 * b1 + b2 * b2;
  out.u_ff[0] = ref.ud[0];
  out.u_ff[1] = ref.ud[1];
  if (bb > 0.0) {
    const double q = g[GainId::kQ0] * (s1 * s1 + s2 * s2 + s3 * s3), root = std::sqrt(a * a + q * bb);
    const double denom = bb + g[GainId::kBReg];
    const double coef = a > 0.0 ? (a + root) / denom : (root - a > 0.0 ? q * bb / ((root - a) * denom) : 0.0);
    out.u_op[0] = -coef * b1;
    out.u_op[1] = -coef * b2;
  }
  for (int i = 0; i < 2; ++i) {
    const double u = out.u_ff[i] + out.u_op[i];
    const bool clipped = std::fabs(u) > options_.u_max;
    out.saturated = out.saturated || clipped;
    out.u[i] = clipped ? std::copysign(options_.u_max, u) : u;
    u_prev_[i] = out.u[i];
  }
  started_ = true;
  return out;
}

OracleResult RunOracle(const Scenario& scenario, const OracleOptions& o) {
  std::string why;
  if (!scenario.IsValid(&why)) throw std::invalid_argument(why);
  OracleController controller(scenario, o);
  LoopWorkspace ws;
  Trajectory traj;
  const RolloutResult res = Simulate(&controller, scenario, &ws, &traj);
  OracleResult r;
  r.diverged = res.diverged();
  r.diverged_time = res.diverged_time;
  r.metrics = res.metrics;
  double late = 0.0;
  long n = 0;
  for (const TrajectoryRow& row : traj.rows) {
    if (row.t < o.late_from - 1e-12) continue;
    late += row.e[0] * row.e[0] + row.e[1] * row.e[1] + row.e[2] * row.e[2];
    ++n;
  }
  if (n > 0) r.tracking_rmse_late = std::sqrt(late / static_cast<double>(n));
  r.target_rmse_late = controller.TargetRmsLate();
  return r;
}

}  // namespace t3tune
