#include "t3tune/control/controller.hpp"

#include <cmath>

namespace t3tune {
namespace {

// sig(x)^p = |x|^p sign(x); p == 0 gives sign(x) (the relay of Table 1's s/m = 2).
inline double SigPow(double x, double p) {
  if (x == 0.0) return 0.0;
  const double m = p == 1.0 ? std::fabs(x) : std::pow(std::fabs(x), p);
  return x > 0.0 ? m : -m;
}

inline double Clamp(double x, double lo, double hi) { return x < lo ? lo : (x > hi ? hi : x); }

}  // namespace

void ControllerState::Reset(const ControllerConfig& config) {
  const ControllerGains& g = config.gains;
  uc = config.compensator_channel == CompensatorChannel::kU1 ? g[GainId::kUc1Init] : g[GainId::kUc2Init];
  sigma1_prev = sigma1_dot = zeta_prev = e3_hat = hold_offset = 0.0;
  u_prev[0] = u_prev[1] = 0.0;
  started = false;
  wbar.assign(config.estimator.flat.upper_rules.begin(), config.estimator.flat.upper_rules.end());
  wlow.assign(config.estimator.flat.lower_rules.begin(), config.estimator.flat.lower_rules.end());
}

ControllerWorkspace::ControllerWorkspace(const ControllerConfig& config)
    : fls(config.estimator.layout),
      regressor(config.estimator.layout),
      x(config.estimator.inputs.size()),
      mfs_(config.estimator.layout.mfs),
      num_levels_(config.estimator.layout.NumLevels()) {}

bool ControllerWorkspace::Fits(const ControllerConfig& config) const {
  return config.estimator.layout.mfs == mfs_ && config.estimator.layout.NumLevels() == num_levels_ &&
         config.estimator.inputs.size() == x.size();
}

ControllerOutput Step(const ControllerConfig& config, const ControllerInput& in, ControllerState* st,
                      ControllerWorkspace* ws) {
  const ControllerGains& g = config.gains;
  const ControllerParts& parts = config.parts;
  const ReferenceSample& ref = in.ref;
  const double ts = config.ts;
  ControllerOutput out;

  const double e1 = in.z[0] - ref.zd[0], e2 = in.z[1] - ref.zd[1], e3 = in.z[2] - ref.zd[2];
  out.e[0] = e1;
  out.e[1] = e2;
  out.e[2] = e3;
  const double z2 = in.z[1];
  const double u1d = ref.ud[0], u2d = ref.ud[1];
  if (!st->started) st->e3_hat = e3;  // the observer starts at the first measurement

  // Sliding variable and the filtered derivative of its measurement (always kept: it may be an FLS input).
  const double c1 = g[GainId::kC1], c2 = g[GainId::kC2], c3 = g[GainId::kC3];
  const double sigma1 = c1 * e1 + c2 * e2 + c3 * e3;
  if (st->started) {
    const double raw = (sigma1 - st->sigma1_prev) / ts;
    st->sigma1_dot += ts / (g[GainId::kDerivTau] + ts) * (raw - st->sigma1_dot);
  }

  // Estimate of Delta = F(z) - F(zd) + d.
  double delta_hat = 0.0;
  const EstimatorModel& est = config.estimator;
  if (parts.estimator) {
    for (size_t i = 0; i < est.inputs.size(); ++i) {
      double v = 0.0;
      switch (est.inputs[i]) {
        case ControllerSignal::kE1: v = e1; break;
        case ControllerSignal::kE2: v = e2; break;
        case ControllerSignal::kE3: v = e3; break;
        case ControllerSignal::kZ1: v = in.z[0]; break;
        case ControllerSignal::kZ2: v = in.z[1]; break;
        case ControllerSignal::kZ3: v = in.z[2]; break;
        case ControllerSignal::kSigma1: v = sigma1; break;
        case ControllerSignal::kSigma1Dot: v = st->sigma1_dot; break;
      }
      ws->x[i] = v;
    }
    const FlsParameters<double> p = {est.flat.centres.data(), est.flat.upper_widths.data(),
                                     est.flat.lower_widths.data(), st->wbar.data(), st->wlow.data()};
    delta_hat = EvaluateFls(est.layout, p, ws->x.data(), &ws->fls, &ws->regressor);
    if (config.estimator_target == EstimatorTarget::kPlant) delta_hat -= ref.zd_dot[2] - ref.zd[1] * u1d;
  }
  out.fhat = delta_hat;

  // Target e*: with hold_manifold, the minimum-norm zero of the linear drift model h(e) = h0 + j . e, where
  // h = Delta_hat + e2 u1d is the e3 drift with the inputs at their reference. h0 = h(e) - j . e at the measured
  // e (first-order filtered, time constant hold_tau; it starts at its first reading), e* = -h0 j / |j|^2.
  double es[3] = {0.0, 0.0, 0.0};
  if (config.tracking_target == TrackingTarget::kHoldManifold) {
    const double j1 = g[GainId::kHoldJ1], j2 = g[GainId::kHoldJ2] + u1d, j3 = g[GainId::kHoldJ3];
    const double jj = j1 * j1 + j2 * j2 + j3 * j3;
    const double h0 = delta_hat + e2 * u1d - (j1 * e1 + j2 * e2 + j3 * e3);
    if (st->started) {
      st->hold_offset += ts / (g[GainId::kHoldTau] + ts) * (h0 - st->hold_offset);
    } else {
      st->hold_offset = h0;
    }
    if (jj > 0.0) {
      // |e*| = |h0| / |j|, kept <= hold_max.
      const double limit = g[GainId::kHoldMax] / std::sqrt(jj);
      const double k = Clamp(-st->hold_offset / jj, -limit, limit);
      es[0] = k * j1;
      es[1] = k * j2;
      es[2] = k * j3;
    }
  }
  for (int i = 0; i < 3; ++i) out.e_target[i] = es[i];
  // The law acts on the shifted error s = e - e* (e* is treated as constant over a step).
  const double s1 = e1 - es[0], s2 = e2 - es[1], s3 = e3 - es[2];

  // sigma1' from measured signals: filtered difference, or the error dynamics with Delta_hat and the inputs
  // currently applied (u_prev; at the first sample u = ud is assumed).
  double sigma1_dot = st->sigma1_dot;
  if (config.sigma_dot_source == SigmaDotSource::kModel) {
    const double v1 = st->started ? st->u_prev[0] - u1d : 0.0;
    const double v2 = st->started ? st->u_prev[1] - u2d : 0.0;
    sigma1_dot = c1 * v1 + c2 * v2 + c3 * (z2 * v1 + e2 * u1d + delta_hat);
  }
  out.sigma1 = sigma1;
  out.sigma1_dot = sigma1_dot;

  // Optimal part, paper (29): v = 1/2 e^T P e, P = L L^T; f = [0, 0, e2 u1d + Delta_hat], g = [[1, 0], [0, 1],
  // [z2, 0]]; a = (Pe) . f, b = (Pe)^T g. Written without cancellation for a <= 0.
  double pe1 = 0.0, pe2 = 0.0, pe3 = 0.0;
  {
    const double l11 = g[GainId::kL11], l21 = g[GainId::kL21], l22 = g[GainId::kL22];
    const double l31 = g[GainId::kL31], l32 = g[GainId::kL32], l33 = g[GainId::kL33];
    const double y1 = l11 * s1 + l21 * s2 + l31 * s3;  // y = L^T s
    const double y2 = l22 * s2 + l32 * s3;
    const double y3 = l33 * s3;
    pe1 = l11 * y1;  // Pe = L y
    pe2 = l21 * y1 + l22 * y2;
    pe3 = l31 * y1 + l32 * y2 + l33 * y3;
  }
  if (parts.optimal) {
    const double a = pe3 * (e2 * u1d + delta_hat);
    const double b1 = pe1 + z2 * pe3;
    const double b2 = config.optimal_inputs == OptimalInputs::kBoth ? pe2 : 0.0;
    const double bb = b1 * b1 + b2 * b2;
    if (bb > 0.0) {
      const double q = g[GainId::kQ0] * (s1 * s1 + s2 * s2 + s3 * s3);
      const double r = std::sqrt(a * a + q * bb);
      const double denom = bb + g[GainId::kBReg];
      double coef = 0.0;
      if (a > 0.0) {
        coef = (a + r) / denom;
      } else if (r - a > 0.0) {
        coef = q * bb / ((r - a) * denom);  // (a + r) / bb = q / (r - a)
      }
      out.u_op[0] = -coef * b1;
      out.u_op[1] = -coef * b2;
    }
  }

  // Compensator output (its integrator is advanced below, after saturation is known). Its input gain
  // gain_uc = d sigma1' / d u_c; normalised, u_c = uc / gain_uc (|gain_uc| kept >= uc_gain_guard, sign kept,
  // + at 0) so that uc reaches sigma1' with gain 1 wherever the guard is inactive.
  const bool comp_u1 = config.compensator_channel == CompensatorChannel::kU1;
  const double gain_uc = comp_u1 ? c1 + c3 * z2 : c2 + (config.couple_u1 ? c1 + c3 * z2 : 0.0);
  double divide_by = 1.0;
  if (config.compensator_normalised) {
    const double guard = g[GainId::kUcGainGuard];
    divide_by = std::fabs(gain_uc) >= guard ? gain_uc : (gain_uc < 0.0 ? -guard : guard);
  }
  out.uc_gain = divide_by;
  const double uc_applied = st->uc / divide_by;
  if (parts.compensator) {
    out.u_c[comp_u1 ? 0 : 1] = uc_applied;
    if (!comp_u1 && config.couple_u1) out.u_c[0] = uc_applied;
  }
  if (parts.feedforward) {
    out.u_ff[0] = u1d;
    out.u_ff[1] = u2d;
  }
  bool clipped[2] = {false, false};
  for (int i = 0; i < 2; ++i) {
    double u = out.u_ff[i] + out.u_op[i] + out.u_c[i];
    if (parts.saturation) {
      const double lim = config.u_max;
      clipped[i] = u > lim || u < -lim;
      u = Clamp(u, -lim, lim);
    }
    out.u[i] = u;
  }
  out.saturated = clipped[0] || clipped[1];

  // Integral terminal sliding mode, paper (54), discretised with forward Euler over Ts:
  // kappa = sigma1 + delta sig(sigma1')^(s/m),
  // uc' = -(eta sgn(kappa) + eps kappa + 1/(delta s/m) sig(sigma1')^(2 - s/m) + zeta').
  const double delta = g[GainId::kDelta], r_sm = g[GainId::kSOverM];
  const double sigma1_target = c1 * es[0] + c2 * es[1] + c3 * es[2];  // 0 unless hold_manifold
  out.kappa = sigma1 - sigma1_target + delta * SigPow(sigma1_dot, r_sm);
  if (parts.compensator) {
    const double sgn = Clamp(out.kappa / g[GainId::kSgnWidth], -1.0, 1.0);
    double duc = -ts * (g[GainId::kEta] * sgn + g[GainId::kEps] * out.kappa +
                        SigPow(sigma1_dot, 2.0 - r_sm) / (delta * r_sm));
    // zeta = sigma1' minus the compensator's own direct contribution to it (paper (46)).
    const double zeta = sigma1_dot - gain_uc * uc_applied;
    if (config.compensator_zeta && st->started) duc -= zeta - st->zeta_prev;
    st->zeta_prev = zeta;
    const int ch = comp_u1 ? 0 : 1;
    const double du = duc / divide_by;  // the change of the applied u_c
    const bool outward = (out.u[ch] > 0.0 && du > 0.0) || (out.u[ch] < 0.0 && du < 0.0);
    if (!(config.anti_windup && clipped[ch] && outward)) st->uc += duc;
  }

  // Adaptation of the consequents, docs/definitions.md ("Online adaptation"): w <- w + mu s xi Ts, projected onto [-w_max, w_max].
  const double pred_error = e3 - st->e3_hat;
  if (parts.estimator && parts.adaptation) {
    double s = pred_error;
    if (config.adaptation_signal == AdaptationSignal::kSlidingVariable) s = sigma1;
    if (config.adaptation_signal == AdaptationSignal::kTrackingError) s = pe3;
    const double k = g[GainId::kMu] * s * ts, wmax = g[GainId::kWMax];
    const size_t m = st->wbar.size();
    for (size_t l = 0; l < m; ++l) {
      st->wbar[l] = Clamp(st->wbar[l] + k * ws->regressor.upper[l], -wmax, wmax);
      st->wlow[l] = Clamp(st->wlow[l] + k * ws->regressor.lower[l], -wmax, wmax);
    }
  }

  // e3 observer (series-parallel): e3_hat' = z2 (u1 - u1d) + e2 u1d + Delta_hat + L (e3 - e3_hat).
  st->e3_hat += ts * (z2 * (out.u[0] - u1d) + e2 * u1d + delta_hat + g[GainId::kObserverGain] * pred_error);
  st->u_prev[0] = out.u[0];
  st->u_prev[1] = out.u[1];
  st->sigma1_prev = sigma1;
  st->started = true;
  return out;
}

}  // namespace t3tune
