// The C text of the FLS evaluation, written to mirror t3tune::EvaluateFls (include/t3tune/fuzzy/fls_evaluator.hpp)
// operation by operation, so that the generated code and the library agree to a few ulp in double precision:
// the same clamp, the same active-MF lists in the same order, the same prefix products over the rule grid
// (the odometer of ForEachRulePrefix), the same summation order. The powers d^p are the one place where the
// two differ by design: the library's UnitPowerPlan (with its vectorised log/exp kernels) and the C code's own
// small plan (products, sqrt, exp(p log d) with libm) are each within a few ulp of pow(), so the results agree
// to a few ulp rather than bit for bit. (On CPUs with FMA the library's multiversioned kernels also fuse
// multiply-adds, which the C code, compiled as strict C99, does not: even T1 and T2 then differ in the last bit.) If EvaluateFls changes its arithmetic, this text must follow;
// tests/deploy_fls_c_test.cpp compares the two on 100 000 random inputs.
//
// "@P@" is replaced by the code's name. The tables it reads (@P@_fls_mfs, ..., the two power plans) and the size
// macros are emitted by fls_c_generator.cpp just before it.
#pragma once

namespace t3tune {
namespace deploy_internal {

constexpr const char* kFlsCTemplate = R"C(
/* One side (upper or lower footprint) of the active MFs of every input. */
typedef struct {
  int count[@P@_FLS_NUM_INPUTS];
  int index[@P@_FLS_NUM_INPUTS * @P@_FLS_MAXMF];
  @P@_real distance[@P@_FLS_NUM_INPUTS * @P@_FLS_MAXMF];
  @P@_real value[@P@_FLS_NUM_INPUTS * @P@_FLS_MAXMF * @P@_FLS_NQ];
  @P@_real sum[@P@_FLS_NUM_INPUTS * @P@_FLS_NQ];
  @P@_real numerator[@P@_FLS_NQ];
} @P@_fls_side;

/* out[q] = 1 - d^p_q for the exponents of one footprint side (1/a_q upper, a_q lower): d itself, a product
   of d's, a square root, or exp(p log d) with one log per distance; each within a few ulp of pow(). */
static void @P@_one_minus_powers(const @P@_fls_plan* plan, @P@_real d, @P@_real* out) {
  @P@_real log_d = @P@_C(0.0);
  int q, k;
  if (d == @P@_C(0.0)) {
    for (q = 0; q < @P@_FLS_NQ; ++q) out[q] = @P@_C(1.0);
    return;
  }
  if (plan->needs_log) log_d = @P@_LOG(d);
  for (q = 0; q < @P@_FLS_NQ; ++q) {
    @P@_real p = d;
    switch (plan->kind[q]) {
      case 0: break;
      case 1: for (k = 1; k < plan->integer[q]; ++k) p *= d; break;
      case 2: p = @P@_SQRT(d); break;
      default: p = @P@_EXP(plan->exponent[q] * log_d); break;
    }
    out[q] = @P@_C(1.0) - p;
  }
}

/* Memberships at every level and their per-input sums over the active MFs. */
static void @P@_fls_memberships(@P@_fls_side* side, const @P@_fls_plan* plan) {
  int i, s, q;
  for (i = 0; i < @P@_FLS_NUM_INPUTS; ++i) {
    @P@_real* sum = &side->sum[i * @P@_FLS_NQ];
    for (q = 0; q < @P@_FLS_NQ; ++q) sum[q] = @P@_C(0.0);
    for (s = 0; s < side->count[i]; ++s) {
      @P@_real* v = &side->value[(i * @P@_FLS_MAXMF + s) * @P@_FLS_NQ];
      @P@_one_minus_powers(plan, side->distance[i * @P@_FLS_MAXMF + s], v);
      for (q = 0; q < @P@_FLS_NQ; ++q) sum[q] += v[q];
    }
  }
}

/* The rule grid is walked as in the library: an odometer over the active slots of inputs 0..n-2 (the later
   input faster), prefix[i + 1][q] = prefix[i][q] * value_i[slot_i][q] recomputed from the first changed input,
   and the last input's slots handled inside each visit. */
static void @P@_fls_prefix(const @P@_fls_side* side, const int* odometer, int depth, @P@_real* prefix) {
  int i, q;
  for (i = depth; i < @P@_FLS_NUM_INPUTS - 1; ++i) {
    const @P@_real* v = &side->value[(i * @P@_FLS_MAXMF + odometer[i]) * @P@_FLS_NQ];
    const @P@_real* from = &prefix[i * @P@_FLS_NQ];
    @P@_real* to = &prefix[(i + 1) * @P@_FLS_NQ];
    for (q = 0; q < @P@_FLS_NQ; ++q) to[q] = from[q] * v[q];
  }
}

static int @P@_fls_rule_base(const @P@_fls_side* side, const int* odometer) {
  int i, base = 0;
  for (i = 0; i < @P@_FLS_NUM_INPUTS - 1; ++i) {
    base += side->index[i * @P@_FLS_MAXMF + odometer[i]] * @P@_fls_stride[i];
  }
  return base;
}

/* Next combination; returns the first input whose slot changed, or -1 after the last one. */
static int @P@_fls_advance(const @P@_fls_side* side, int* odometer) {
  int i = @P@_FLS_NUM_INPUTS - 2;
  while (i >= 0 && ++odometer[i] == side->count[i]) {
    odometer[i] = 0;
    --i;
  }
  return i;
}

/* numerator[q] = sum over the spanned rules of firing * consequent. */
static void @P@_fls_accumulate(@P@_fls_side* side, const @P@_real* rules) {
  const int last = @P@_FLS_NUM_INPUTS - 1;
  const int last_count = side->count[last];
  const int* last_index = &side->index[last * @P@_FLS_MAXMF];
  const @P@_real* last_value = &side->value[last * @P@_FLS_MAXMF * @P@_FLS_NQ];
  const @P@_real* prefix_last;
  @P@_real* num = side->numerator;
  @P@_real prefix[@P@_FLS_NUM_INPUTS * @P@_FLS_NQ];
  @P@_real t[@P@_FLS_NQ];
  int odometer[@P@_FLS_NUM_INPUTS];
  int i, q, s, depth = 0;
  for (q = 0; q < @P@_FLS_NQ; ++q) num[q] = @P@_C(0.0);
  for (q = 0; q < @P@_FLS_NQ; ++q) prefix[q] = @P@_C(1.0);
  for (i = 0; i < last; ++i) odometer[i] = 0;
  prefix_last = &prefix[last * @P@_FLS_NQ];
  do {
    int base;
    @P@_fls_prefix(side, odometer, depth, prefix);
    base = @P@_fls_rule_base(side, odometer);
    for (q = 0; q < @P@_FLS_NQ; ++q) t[q] = @P@_C(0.0);
    for (s = 0; s < last_count; ++s) {
      const @P@_real w = rules[base + last_index[s]];
      const @P@_real* v = last_value + s * @P@_FLS_NQ;
      for (q = 0; q < @P@_FLS_NQ; ++q) t[q] += v[q] * w;
    }
    for (q = 0; q < @P@_FLS_NQ; ++q) num[q] += prefix_last[q] * t[q];
    depth = @P@_fls_advance(side, odometer);
  } while (depth >= 0);
}

/* out[l] = sum_q gain_q * firing_lq for the spanned rules (the regressor). */
static void @P@_fls_spread(const @P@_fls_side* side, const @P@_real* gain, @P@_real* out) {
  const int last = @P@_FLS_NUM_INPUTS - 1;
  const int last_count = side->count[last];
  const int* last_index = &side->index[last * @P@_FLS_MAXMF];
  const @P@_real* last_value = &side->value[last * @P@_FLS_MAXMF * @P@_FLS_NQ];
  const @P@_real* prefix_last;
  @P@_real prefix[@P@_FLS_NUM_INPUTS * @P@_FLS_NQ];
  int odometer[@P@_FLS_NUM_INPUTS];
  int i, q, s, depth = 0;
  for (q = 0; q < @P@_FLS_NQ; ++q) prefix[q] = gain[q];
  for (i = 0; i < last; ++i) odometer[i] = 0;
  prefix_last = &prefix[last * @P@_FLS_NQ];
  do {
    int base;
    @P@_fls_prefix(side, odometer, depth, prefix);
    base = @P@_fls_rule_base(side, odometer);
    for (s = 0; s < last_count; ++s) {
      const @P@_real* v = last_value + s * @P@_FLS_NQ;
      @P@_real xi = prefix_last[0] * v[0];
      for (q = 1; q < @P@_FLS_NQ; ++q) xi += prefix_last[q] * v[q];
      out[base + last_index[s]] = xi;
    }
    depth = @P@_fls_advance(side, odometer);
  } while (depth >= 0);
}

static @P@_real @P@_fls_fill(@P@_real* xi_upper, @P@_real* xi_lower, @P@_real y) {
  int l;
  if (xi_upper != NULL && xi_lower != NULL) {
    for (l = 0; l < @P@_FLS_NUM_RULES; ++l) xi_upper[l] = y;
    for (l = 0; l < @P@_FLS_NUM_RULES; ++l) xi_lower[l] = y;
  }
  return y;
}

@P@_real @P@_fls(const @P@_real* x, const @P@_real* wbar, const @P@_real* wlow, @P@_real* xi_upper,
                 @P@_real* xi_lower) {
  @P@_fls_side up, lo;
  @P@_real gain[@P@_FLS_NQ];
  @P@_real y = @P@_C(0.0);
  int i, j, q, any_empty = 0, use_lower = !@P@_FLS_TIED;

  /* 1. Clamp each input to [min c, max c]; collect the MFs whose upper (and lower) support contains it. */
  for (i = 0; i < @P@_FLS_NUM_INPUTS; ++i) {
    const int off = @P@_fls_offset[i];
    const @P@_real* c = &@P@_fls_centres[off];
    @P@_real xi;
    int nu = 0, nl = 0;
    if (!(x[i] == x[i])) return @P@_fls_fill(xi_upper, xi_lower, @P@_NAN);
    xi = x[i] < @P@_fls_low[i] ? @P@_fls_low[i] : (@P@_fls_high[i] < x[i] ? @P@_fls_high[i] : x[i]);
    for (j = 0; j < @P@_fls_mfs[i]; ++j) {
      @P@_real diff = xi - c[j];
      const @P@_real wu = @P@_fls_upper_widths[off + j];
      if (diff < @P@_C(0.0)) diff = -diff;
      if (diff < wu) {
        up.index[i * @P@_FLS_MAXMF + nu] = j;
        up.distance[i * @P@_FLS_MAXMF + nu] = diff / wu;
        ++nu;
      }
      if (!@P@_FLS_TIED) {
        const @P@_real wl = @P@_fls_lower_widths[off + j];
        if (diff < wl) {
          lo.index[i * @P@_FLS_MAXMF + nl] = j;
          lo.distance[i * @P@_FLS_MAXMF + nl] = diff / wl;
          ++nl;
        }
      }
    }
    up.count[i] = nu;
    lo.count[i] = nl;
    if (nu == 0) any_empty = 1;
    if (nl == 0) use_lower = 0;
  }
  if (any_empty) return @P@_fls_fill(xi_upper, xi_lower, @P@_C(0.0));

  /* 2. Memberships; the lower footprint only when every input has an active lower MF (else it fires 0). */
  @P@_fls_memberships(&up, &@P@_fls_upper_plan);
  if (use_lower) @P@_fls_memberships(&lo, &@P@_fls_lower_plan);

  /* 3. Numerators per level. */
  @P@_fls_accumulate(&up, wbar);
  if (use_lower) @P@_fls_accumulate(&lo, wlow);

  /* 4. Type reduction: y = sum_q weight_q N_q / D_q with D_q = prod_i sum_upper + prod_i sum_lower. */
  for (q = 0; q < @P@_FLS_NQ; ++q) {
    @P@_real du = up.sum[q], denominator, numerator;
    for (i = 1; i < @P@_FLS_NUM_INPUTS; ++i) du *= up.sum[i * @P@_FLS_NQ + q];
    denominator = du;
    numerator = up.numerator[q];
    if (use_lower) {
      @P@_real dl = lo.sum[q];
      for (i = 1; i < @P@_FLS_NUM_INPUTS; ++i) dl *= lo.sum[i * @P@_FLS_NQ + q];
      denominator += dl;
      numerator += lo.numerator[q];
    }
    if (denominator == @P@_C(0.0)) {
      gain[q] = @P@_C(0.0);
      continue;
    }
    gain[q] = @P@_fls_level_weight[q] / denominator;
    y += gain[q] * numerator;
    if (@P@_FLS_TIED) gain[q] *= @P@_C(0.5);  /* T1: the regressor splits dy/dw between the tied halves */
  }

  /* 5. Regressor (optional): xi_upper . wbar + xi_lower . wlow == y. */
  if (xi_upper != NULL && xi_lower != NULL) {
    int l;
    for (l = 0; l < @P@_FLS_NUM_RULES; ++l) xi_upper[l] = @P@_C(0.0);
    for (l = 0; l < @P@_FLS_NUM_RULES; ++l) xi_lower[l] = @P@_C(0.0);
    @P@_fls_spread(&up, gain, xi_upper);
    if (@P@_FLS_TIED) {
      for (l = 0; l < @P@_FLS_NUM_RULES; ++l) xi_lower[l] = xi_upper[l];
    } else if (use_lower) {
      @P@_fls_spread(&lo, gain, xi_lower);
    }
  }
  return y;
}
)C";

// First-order consequents (appended after kFlsCTemplate, whose @P@_fls is then @P@_fls_of_rule_values):
// the rule values c0 + sum_i c_i x_i at the clamped inputs in the library's order, the evaluation on them,
// and the regressor spread over the terms (a slope's entry is its rule's times the clamped input).
constexpr const char* kFlsFirstOrderCTemplate = R"C(
@P@_real @P@_fls(const @P@_real* x, const @P@_real* wbar, const @P@_real* wlow, @P@_real* xi_upper,
                 @P@_real* xi_lower) {
  @P@_real xc[@P@_FLS_NUM_INPUTS];
  @P@_real value_upper[@P@_FLS_NUM_RULES], value_lower[@P@_FLS_NUM_RULES];
  @P@_real rule_xi_upper[@P@_FLS_NUM_RULES], rule_xi_lower[@P@_FLS_NUM_RULES];
  const int want = xi_upper != NULL && xi_lower != NULL;
  @P@_real y;
  int i, l;
  for (i = 0; i < @P@_FLS_NUM_INPUTS; ++i) {
    xc[i] = x[i] < @P@_fls_low[i] ? @P@_fls_low[i] : (@P@_fls_high[i] < x[i] ? @P@_fls_high[i] : x[i]);
  }
  for (l = 0; l < @P@_FLS_NUM_RULES; ++l) {
    const @P@_real* cu = &wbar[l * @P@_FLS_RULE_TERMS];
    const @P@_real* cl = &wlow[l * @P@_FLS_RULE_TERMS];
    @P@_real su = cu[0], sl = cl[0];
    for (i = 0; i < @P@_FLS_NUM_INPUTS; ++i) {
      su += cu[1 + i] * xc[i];
      sl += cl[1 + i] * xc[i];
    }
    value_upper[l] = su;
    value_lower[l] = sl;
  }
  y = @P@_fls_of_rule_values(x, value_upper, value_lower, want ? rule_xi_upper : NULL, want ? rule_xi_lower : NULL);
  if (want) {
    for (l = 0; l < @P@_FLS_NUM_RULES; ++l) {
      @P@_real* ou = &xi_upper[l * @P@_FLS_RULE_TERMS];
      @P@_real* ol = &xi_lower[l * @P@_FLS_RULE_TERMS];
      ou[0] = rule_xi_upper[l];
      ol[0] = rule_xi_lower[l];
      for (i = 0; i < @P@_FLS_NUM_INPUTS; ++i) {
        ou[1 + i] = rule_xi_upper[l] * xc[i];
        ol[1 + i] = rule_xi_lower[l] * xc[i];
      }
    }
  }
  return y;
}
)C";

}  // namespace deploy_internal
}  // namespace t3tune
