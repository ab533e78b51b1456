#include "workflows/oracle_benchmark.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "t3tune/dynamics/reference.hpp"
#include "t3tune/sim/error_dynamics.hpp"
#include "t3tune/sim/noise.hpp"
#include "t3tune/sim/rk4.hpp"

namespace t3tune {
namespace {

// h(e) = Delta(e) + e2 u1d: e3' with the inputs at their reference.
double HoldResidual(const ChainedPlant& plant, const double* zd, double d, double u1d, const double* e) {
  return plant.FDifference(zd, e) + d + e[1] * u1d;
}

}  // namespace

void OracleTargetAt(OracleTarget target, const ChainedPlant& plant, double t, double z3d, double* e_star) {
  e_star[0] = e_star[1] = e_star[2] = 0.0;
  if (target == OracleTarget::kZero) return;
  const double d = plant.D(t);
  if (target == OracleTarget::kSpread) {
    e_star[0] = e_star[1] = e_star[2] = -d / 3.0;
    return;
  }
  const ReferenceSample ref = Reference::Sample(plant, t, z3d);
  const double u1d = ref.ud[0];
  // Minimum-norm Gauss-Newton on h(e) = 0 from e = 0: e <- J^T (J e - h(e)) / |J|^2 (central-difference J);
  // its fixed points satisfy h = 0 and e parallel to grad h (the Lagrange condition). Linear convergence.
  for (int it = 0; it < 100; ++it) {
    const double h0 = HoldResidual(plant, ref.zd, d, u1d, e_star);
    double jac[3], jj = 0.0, je = 0.0;
    for (int i = 0; i < 3; ++i) {
      double ep[3] = {e_star[0], e_star[1], e_star[2]}, em[3] = {e_star[0], e_star[1], e_star[2]};
      const double step = 1e-6 * (1.0 + std::fabs(e_star[i]));
      ep[i] += step;
      em[i] -= step;
      jac[i] = (HoldResidual(plant, ref.zd, d, u1d, ep) - HoldResidual(plant, ref.zd, d, u1d, em)) / (2.0 * step);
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

OracleResult RunOracle(const Scenario& scenario, const OracleOptions& o) {
  std::string why;
  if (!scenario.IsValid(&why)) throw std::invalid_argument(why);
  const ChainedPlant plant{scenario.function, scenario.disturbance};
  GaussianNoise process(scenario.process_seed, scenario.process_noise_variance);
  GaussianNoise measurement(scenario.measurement_seed, scenario.measurement_noise_variance);
  MetricsAccumulator acc(scenario.ts);
  const ControllerGains& g = o.gains;
  const double l11 = g[GainId::kL11], l21 = g[GainId::kL21], l22 = g[GainId::kL22];
  const double l31 = g[GainId::kL31], l32 = g[GainId::kL32], l33 = g[GainId::kL33];
  const double q0 = g[GainId::kQ0], b_reg = g[GainId::kBReg];

  double x[kErrorStateSize] = {scenario.initial_error[0], scenario.initial_error[1], scenario.initial_error[2], 0.0};
  const int n = scenario.NumSteps(), substeps = scenario.SubstepsPerSample();
  const double h = scenario.ts / substeps;
  OracleResult r;
  double late_sum = 0.0, target_sum = 0.0;
  long late_n = 0;
  for (int k = 0; k <= n; ++k) {
    const double t = k * scenario.ts;
    const double norm_e = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    if (!std::isfinite(norm_e) || !std::isfinite(x[3]) || norm_e > scenario.divergence_bound) {
      r.diverged = true;
      r.diverged_time = t;
      break;
    }
    const ReferenceSample ref = Reference::Sample(plant, t, x[3]);
    // What the oracle sees: the measured error and the true Delta at the true state.
    double e[3];
    for (int i = 0; i < 3; ++i) e[i] = x[i] + measurement.Next();
    const double delta = plant.FDifference(ref.zd, x) + plant.D(t);
    double es[3], es_next[3], es_prev[3];
    OracleTargetAt(o.target, plant, t, x[3], es);
    OracleTargetAt(o.target, plant, t + h, x[3], es_next);
    OracleTargetAt(o.target, plant, t - h, x[3], es_prev);
    double es_dot[3];
    for (int i = 0; i < 3; ++i) es_dot[i] = (es_next[i] - es_prev[i]) / (2.0 * h);

    acc.AddSample(x, delta, delta);
    if (t >= o.late_from - 1e-12) {
      late_sum += norm_e * norm_e;
      target_sum += es[0] * es[0] + es[1] * es[1] + es[2] * es[2];
      ++late_n;
    }
    if (k == n) break;

    // Sontag's law on s = e - e*: s' = f + g v with f = [-e1*', -e2*', Delta + e2 u1d - e3*'],
    // g = [[1, 0], [0, 1], [z2, 0]]; V = 1/2 s^T P s, P = L L^T; a = (Ps) . f, b = (Ps)^T g.
    const double s1 = e[0] - es[0], s2 = e[1] - es[1], s3 = e[2] - es[2];
    const double y1 = l11 * s1 + l21 * s2 + l31 * s3, y2 = l22 * s2 + l32 * s3, y3 = l33 * s3;
    const double p1 = l11 * y1, p2 = l21 * y1 + l22 * y2, p3 = l31 * y1 + l32 * y2 + l33 * y3;
    const double z2 = ref.zd[1] + e[1], u1d = ref.ud[0];
    const double a = -p1 * es_dot[0] - p2 * es_dot[1] + p3 * (delta + e[1] * u1d - es_dot[2]);
    const double b1 = p1 + z2 * p3, b2 = p2, bb = b1 * b1 + b2 * b2;
    double u[2] = {ref.ud[0], ref.ud[1]};
    if (bb > 0.0) {
      const double q = q0 * (s1 * s1 + s2 * s2 + s3 * s3), root = std::sqrt(a * a + q * bb);
      const double coef = a > 0.0 ? (a + root) / (bb + b_reg) : (root - a > 0.0 ? q * bb / ((root - a) * (bb + b_reg)) : 0.0);
      u[0] -= coef * b1;
      u[1] -= coef * b2;
    }
    bool saturated = false;
    for (double& ui : u) {
      if (std::fabs(ui) > o.u_max) {
        saturated = true;
        ui = ui > 0.0 ? o.u_max : -o.u_max;
      }
    }
    acc.AddInput(u, saturated);
    const double w = process.Next();
    auto rhs = [&](double tt, const double* xx, double* dx) { ErrorDynamics(plant, tt, xx, u, w, dx); };
    for (int j = 0; j < substeps; ++j) Rk4Step<kErrorStateSize>(rhs, t + j * h, h, x);
  }
  if (!r.diverged) r.diverged_time = scenario.t_final;
  r.metrics = acc.Finish();
  if (late_n > 0) {
    r.tracking_rmse_late = std::sqrt(late_sum / static_cast<double>(late_n));
    r.target_rmse_late = std::sqrt(target_sum / static_cast<double>(late_n));
  }
  return r;
}

}  // namespace t3tune
