// The C text of one controller step, written to mirror t3tune::Step (src/control/controller.cpp) statement by
// statement, so that the generated code and the library agree in double precision (the same bits but for the
// few ulp by which the FLS evaluations differ, see fls_c_template.hpp). The
// composition switches are compile-time constants (@P@_CFG_*) tested with plain `if`, so the text stays a
// line-by-line image of the C++ and the compiler folds the dead branches. If Step changes, this text must
// follow; tests/deploy_controller_c_test.cpp compares the two on random inputs and states and over whole
// closed-loop runs, every step.
//
// "@P@" is replaced by the code's name; "@FLS_INPUTS@" by the assignments of the estimator's inputs
// (x[i] = e1, ...). The gains table @P@_gains, the @P@_G_* indices, the @P@_CFG_* switches, @P@_TS,
// and the initial consequents are emitted by controller_c_generator.cpp just before it.
#pragma once

namespace t3tune {
namespace deploy_internal {

constexpr const char* kControllerCTemplate = R"C(
/* sig(x)^p = |x|^p sign(x). */
static @P@_real @P@_sig_pow(@P@_real x, @P@_real p) {
  @P@_real m;
  if (x == @P@_C(0.0)) return @P@_C(0.0);
  m = p == @P@_C(1.0) ? @P@_FABS(x) : @P@_POW(@P@_FABS(x), p);
  return x > @P@_C(0.0) ? m : -m;
}

static @P@_real @P@_clamp(@P@_real x, @P@_real lo, @P@_real hi) { return x < lo ? lo : (x > hi ? hi : x); }

/* Finite (not NaN, not +-inf) without libm: NaN != NaN, and inf - inf is NaN. */
static int @P@_finite(@P@_real x) { return x == x && x - x == @P@_C(0.0); }

/* The status bits of the inputs @P@_step reads: z[0..2]; ref->zd[0..2], ref->ud[0..1], ref->zd_dot[2]. */
static int @P@_input_status(const @P@_real z[3], const @P@_reference* ref) {
  int status = @P@_STATUS_OK, i;
  for (i = 0; i < 3; ++i) {
    if (!@P@_finite(z[i])) status |= @P@_STATUS_BAD_MEASUREMENT;
    if (!@P@_finite(ref->zd[i])) status |= @P@_STATUS_BAD_REFERENCE;
  }
  if (!@P@_finite(ref->ud[0]) || !@P@_finite(ref->ud[1]) || !@P@_finite(ref->zd_dot[2])) {
    status |= @P@_STATUS_BAD_REFERENCE;
  }
  return status;
}

void @P@_init(@P@_state* st) {
  const @P@_real* g = @P@_gains;
  int l;
  st->uc = @P@_CFG_COMPENSATOR_U1 ? g[@P@_G_UC1_INIT] : g[@P@_G_UC2_INIT];
  st->sigma1_prev = st->sigma1_dot = st->zeta_prev = st->e3_hat = st->hold_offset = @P@_C(0.0);
  st->u_prev[0] = st->u_prev[1] = @P@_C(0.0);
  st->started = 0;
  st->have_input = 0;
  st->u_max = @P@_U_MAX_DEFAULT;
  for (l = 0; l < @P@_NUM_CONSEQUENTS; ++l) {
    st->wbar[l] = @P@_initial_upper_rules[l];
    st->wlow[l] = @P@_initial_lower_rules[l];
    st->xi_upper[l] = st->xi_lower[l] = @P@_C(0.0);
  }
}

int @P@_step(@P@_state* st, @P@_real t, const @P@_real z_in[3], const @P@_reference* ref_in, @P@_real u_out[2],
             @P@_output* parts) {
  const @P@_real* g = @P@_gains;
  const @P@_real* z = z_in;
  const @P@_reference* ref = ref_in;
  const int status = @P@_input_status(z_in, ref_in);
  const @P@_real ts = @P@_TS;
  @P@_output out;
  @P@_real e1, e2, e3, z2, u1d, u2d, c1, c2, c3, sigma1, delta_hat, sigma1_dot, pe1, pe2, pe3, delta, r_sm;
  @P@_real pred_error, es[3], s1, s2, s3, gain_uc, divide_by, uc_applied;
  int comp_u1, clipped[2], i;
  (void)t; /* the law is time-invariant given the reference; t is part of the interface */

  for (i = 0; i < 2; ++i) out.u[i] = out.u_ff[i] = out.u_op[i] = out.u_c[i] = @P@_C(0.0);
  out.fhat = out.sigma1 = out.sigma1_dot = out.kappa = @P@_C(0.0);
  out.e_target[0] = out.e_target[1] = out.e_target[2] = @P@_C(0.0);
  out.uc_gain = @P@_C(1.0);
  out.saturated = 0;

  /* A non-finite input never reaches the state: the step runs on the last finite sample (measurement and
     reference as a whole); before any finite sample it outputs u = 0 and changes nothing. */
  if (status != @P@_STATUS_OK) {
    if (!st->have_input) {
      u_out[0] = u_out[1] = @P@_C(0.0);
      if (parts != NULL) *parts = out;
      return status;
    }
    if (status & @P@_STATUS_BAD_MEASUREMENT) z = st->z_last;
    if (status & @P@_STATUS_BAD_REFERENCE) ref = &st->ref_last;
  }
  for (i = 0; i < 3; ++i) st->z_last[i] = z[i];
  st->ref_last = *ref;
  st->have_input = 1;

  e1 = z[0] - ref->zd[0];
  e2 = z[1] - ref->zd[1];
  e3 = z[2] - ref->zd[2];
  out.e[0] = e1;
  out.e[1] = e2;
  out.e[2] = e3;
  z2 = z[1];
  u1d = ref->ud[0];
  u2d = ref->ud[1];
  if (!st->started) st->e3_hat = e3; /* the observer starts at the first measurement */

  /* Sliding variable and the filtered derivative of its measurement. */
  c1 = g[@P@_G_C1];
  c2 = g[@P@_G_C2];
  c3 = g[@P@_G_C3];
  sigma1 = c1 * e1 + c2 * e2 + c3 * e3;
  if (st->started) {
    const @P@_real raw = (sigma1 - st->sigma1_prev) / ts;
    st->sigma1_dot += ts / (g[@P@_G_DERIV_TAU] + ts) * (raw - st->sigma1_dot);
  }

  /* Estimate of Delta = F(z) - F(zd) + d; the regressor is kept in the state for the adaptation below. */
  delta_hat = @P@_C(0.0);
  if (@P@_CFG_ESTIMATOR) {
    @P@_real x[@P@_FLS_NUM_INPUTS];
@FLS_INPUTS@
    delta_hat = @P@_fls(x, st->wbar, st->wlow, st->xi_upper, st->xi_lower);
    if (@P@_CFG_TARGET_PLANT) delta_hat -= ref->zd_dot[2] - ref->zd[1] * u1d;
  }
  out.fhat = delta_hat;

  /* Target e*: with hold_manifold, the minimum-norm zero of the linear drift model h(e) = h0 + j . e, h0 read
     at the measured e and first-order filtered (time constant hold_tau; it starts at its first reading),
     e* = -h0 j / |j|^2 with |e*| <= hold_max. The law acts on s = e - e*. */
  es[0] = es[1] = es[2] = @P@_C(0.0);
  if (@P@_CFG_TARGET_HOLD) {
    const @P@_real j1 = g[@P@_G_HOLD_J1], j2 = g[@P@_G_HOLD_J2] + u1d, j3 = g[@P@_G_HOLD_J3];
    const @P@_real jj = j1 * j1 + j2 * j2 + j3 * j3;
    const @P@_real h0 = delta_hat + e2 * u1d - (j1 * e1 + j2 * e2 + j3 * e3);
    if (st->started) {
      st->hold_offset += ts / (g[@P@_G_HOLD_TAU] + ts) * (h0 - st->hold_offset);
    } else {
      st->hold_offset = h0;
    }
    if (jj > @P@_C(0.0)) {
      const @P@_real limit = g[@P@_G_HOLD_MAX] / @P@_SQRT(jj);
      const @P@_real k = @P@_clamp(-st->hold_offset / jj, -limit, limit);
      es[0] = k * j1;
      es[1] = k * j2;
      es[2] = k * j3;
    }
  }
  for (i = 0; i < 3; ++i) out.e_target[i] = es[i];
  s1 = e1 - es[0];
  s2 = e2 - es[1];
  s3 = e3 - es[2];

  /* sigma1' from measured signals: filtered difference, or the error dynamics with Delta_hat and the inputs
     currently applied (at the first sample u = ud). */
  sigma1_dot = st->sigma1_dot;
  if (@P@_CFG_SIGMA_DOT_MODEL) {
    const @P@_real v1 = st->started ? st->u_prev[0] - u1d : @P@_C(0.0);
    const @P@_real v2 = st->started ? st->u_prev[1] - u2d : @P@_C(0.0);
    sigma1_dot = c1 * v1 + c2 * v2 + c3 * (z2 * v1 + e2 * u1d + delta_hat);
  }
  out.sigma1 = sigma1;
  out.sigma1_dot = sigma1_dot;

  /* Optimal part, paper (29), with P = L L^T; written without cancellation for a <= 0. */
  {
    const @P@_real l11 = g[@P@_G_L11], l21 = g[@P@_G_L21], l22 = g[@P@_G_L22];
    const @P@_real l31 = g[@P@_G_L31], l32 = g[@P@_G_L32], l33 = g[@P@_G_L33];
    const @P@_real y1 = l11 * s1 + l21 * s2 + l31 * s3;
    const @P@_real y2 = l22 * s2 + l32 * s3;
    const @P@_real y3 = l33 * s3;
    pe1 = l11 * y1;
    pe2 = l21 * y1 + l22 * y2;
    pe3 = l31 * y1 + l32 * y2 + l33 * y3;
  }
  if (@P@_CFG_OPTIMAL) {
    const @P@_real a = pe3 * (e2 * u1d + delta_hat);
    const @P@_real b1 = pe1 + z2 * pe3;
    const @P@_real b2 = @P@_CFG_OPTIMAL_BOTH ? pe2 : @P@_C(0.0);
    const @P@_real bb = b1 * b1 + b2 * b2;
    if (bb > @P@_C(0.0)) {
      const @P@_real q = g[@P@_G_Q0] * (s1 * s1 + s2 * s2 + s3 * s3);
      const @P@_real r = @P@_SQRT(a * a + q * bb);
      const @P@_real denom = bb + g[@P@_G_B_REG];
      @P@_real coef = @P@_C(0.0);
      if (a > @P@_C(0.0)) {
        coef = (a + r) / denom;
      } else if (r - a > @P@_C(0.0)) {
        coef = q * bb / ((r - a) * denom);
      }
      out.u_op[0] = -coef * b1;
      out.u_op[1] = -coef * b2;
    }
  }

  /* Compensator output (its integrator is advanced below, after saturation is known). Its input gain
     gain_uc = d sigma1' / d u_c; normalised, u_c = uc / gain_uc (|gain_uc| kept >= uc_gain_guard, sign kept,
     + at 0). */
  comp_u1 = @P@_CFG_COMPENSATOR_U1;
  gain_uc = comp_u1 ? c1 + c3 * z2 : c2 + (@P@_CFG_COUPLE_U1 ? c1 + c3 * z2 : @P@_C(0.0));
  divide_by = @P@_C(1.0);
  if (@P@_CFG_COMPENSATOR_NORMALISED) {
    const @P@_real guard = g[@P@_G_UC_GAIN_GUARD];
    divide_by = @P@_FABS(gain_uc) >= guard ? gain_uc : (gain_uc < @P@_C(0.0) ? -guard : guard);
  }
  out.uc_gain = divide_by;
  uc_applied = st->uc / divide_by;
  if (@P@_CFG_COMPENSATOR) {
    out.u_c[comp_u1 ? 0 : 1] = uc_applied;
    if (!comp_u1 && @P@_CFG_COUPLE_U1) out.u_c[0] = uc_applied;
  }
  if (@P@_CFG_FEEDFORWARD) {
    out.u_ff[0] = u1d;
    out.u_ff[1] = u2d;
  }
  clipped[0] = clipped[1] = 0;
  for (i = 0; i < 2; ++i) {
    @P@_real u = out.u_ff[i] + out.u_op[i] + out.u_c[i];
    if (@P@_CFG_SATURATION) {
      const @P@_real lim = st->u_max;
      clipped[i] = u > lim || u < -lim;
      u = @P@_clamp(u, -lim, lim);
    }
    out.u[i] = u;
  }
  out.saturated = clipped[0] || clipped[1];

  /* Integral terminal sliding mode, paper (54), forward Euler over Ts. */
  delta = g[@P@_G_DELTA];
  r_sm = g[@P@_G_S_OVER_M];
  out.kappa = sigma1 - (c1 * es[0] + c2 * es[1] + c3 * es[2]) + delta * @P@_sig_pow(sigma1_dot, r_sm);
  if (@P@_CFG_COMPENSATOR) {
    const @P@_real sgn = @P@_clamp(out.kappa / g[@P@_G_SGN_WIDTH], @P@_C(-1.0), @P@_C(1.0));
    @P@_real duc = -ts * (g[@P@_G_ETA] * sgn + g[@P@_G_EPS] * out.kappa +
                          @P@_sig_pow(sigma1_dot, @P@_C(2.0) - r_sm) / (delta * r_sm));
    const @P@_real zeta = sigma1_dot - gain_uc * uc_applied;
    const int ch = comp_u1 ? 0 : 1;
    @P@_real du;
    int outward;
    if (@P@_CFG_COMPENSATOR_ZETA && st->started) duc -= zeta - st->zeta_prev;
    st->zeta_prev = zeta;
    du = duc / divide_by; /* the change of the applied u_c */
    outward = (out.u[ch] > @P@_C(0.0) && du > @P@_C(0.0)) || (out.u[ch] < @P@_C(0.0) && du < @P@_C(0.0));
    if (!(@P@_CFG_ANTI_WINDUP && clipped[ch] && outward)) st->uc += duc;
  }

  /* Adaptation of the consequents: w <- w + mu s xi Ts, projected onto [-w_max, w_max]. */
  pred_error = e3 - st->e3_hat;
  if (@P@_CFG_ESTIMATOR && @P@_CFG_ADAPTATION) {
    @P@_real s = pred_error, k, wmax;
    int l;
    if (@P@_CFG_ADAPT_SLIDING_VARIABLE) s = sigma1;
    if (@P@_CFG_ADAPT_TRACKING_ERROR) s = pe3;
    k = g[@P@_G_MU] * s * ts;
    wmax = g[@P@_G_W_MAX];
    for (l = 0; l < @P@_NUM_CONSEQUENTS; ++l) {
      st->wbar[l] = @P@_clamp(st->wbar[l] + k * st->xi_upper[l], -wmax, wmax);
      st->wlow[l] = @P@_clamp(st->wlow[l] + k * st->xi_lower[l], -wmax, wmax);
    }
  }

  /* e3 observer (series-parallel). */
  st->e3_hat += ts * (z2 * (out.u[0] - u1d) + e2 * u1d + delta_hat + g[@P@_G_OBSERVER_GAIN] * pred_error);
  st->u_prev[0] = out.u[0];
  st->u_prev[1] = out.u[1];
  st->sigma1_prev = sigma1;
  st->started = 1;
  u_out[0] = out.u[0];
  u_out[1] = out.u[1];
  if (parts != NULL) *parts = out;
  return status;
}
)C";

}  // namespace deploy_internal
}  // namespace t3tune
