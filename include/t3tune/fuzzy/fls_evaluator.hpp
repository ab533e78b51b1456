// Evaluation of a T1/T2/T3 FLS (SPEC section 2), written once for any scalar so that ceres::Jet
// flows through it (identification) and plain doubles run fast (rollouts, eval).
//
//   FlsLayout layout(model);
//   FlsWorkspace<double> ws(layout);                     // reusable; no allocation per evaluation
//   FlsFlatParameters flat(model);                       // or arrays of Jets packed the same way
//   FlsRegressor<double> reg(layout);                    // optional
//   double y = EvaluateFls(layout, flat.View(), x, &ws, &reg);   // x: one value per input
//
// What is computed (SPEC section 2): each input clamped to [min_j c_ij, max_j c_ij]; memberships
// U_a = 1 - min(1, |x - c| / wu)^(1/a), L_a = 1 - min(1, |x - c| / wl)^a at every distinct slice level;
// product firing over the full grid (last input fastest); per level F_a = sum_l (Ubar wbar + Llow wlow) /
// sum_l (Ubar + Llow); y = sum_k (au_k F_au_k + al_k F_al_k) / sum_k (au_k + al_k).
//
// How: only MFs whose support contains the input are visited (|x - c| < w), and only the rules they span;
// the denominator factorises over inputs (sum_l prod_i = prod_i sum_j); powers come from the layout's
// UnitPowerPlan (one log per distance at most, both footprint sides in one batch). T1 (layout.type == kT1)
// ignores the lower arrays and computes the upper footprint once: with wl == wu and wlow == wbar the SPEC
// formula reduces to sum Ubar wbar / sum Ubar. One kernel (EvaluateKernel) does all of it for any scalar; for
// double it is instantiated with the level count fixed (1, 2, 4 or 8 lanes, padded with zero memberships) and
// compiled for AVX2 / AVX-512 with vectorised log and exp (fls_evaluator.cpp); Jets use the general kernel.
// docs/evaluator.md has the measured costs.
//
// Conventions:
// - Parameter arrays are flat: centres/upper_widths/lower_widths have layout.NumMfsTotal() entries (input i's
//   MFs start at layout.mf_offset[i]); the rule vectors have layout.num_rules entries. For T1 pass the same
//   arrays for upper and lower (the lower ones are not read).
// - Regressor: y = reg.upper . wbar + reg.lower . wlow exactly (SPEC's xi_u, xi_l). For T1 both halves are
//   equal (each is half of dy/dw of the tied consequent w = wbar = wlow).
// - Zero denominator (the clamped input falls in a gap of the upper supports): that level contributes 0, y = 0,
//   the regressor is 0, and ws->zero_denominators counts the evaluation once.
// - A NaN input gives y = NaN (and a NaN regressor): NaN is propagated, never turned into a number.
// - Derivatives: at |x - c| == 0 the membership's derivative is taken as 0 (SPEC), so Jets never see NaN.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

#include "t3tune/fuzzy/fls_layout.hpp"
#include "t3tune/fuzzy/fls_model.hpp"
#include "t3tune/fuzzy/unit_power.hpp"

namespace t3tune {

template <typename T>
struct FlsParameters {
  const T* centres = nullptr;
  const T* upper_widths = nullptr;
  const T* lower_widths = nullptr;
  const T* upper_rules = nullptr;
  const T* lower_rules = nullptr;
};

// A model's numbers flattened in the evaluator's order (see FlsParameters).
struct FlsFlatParameters {
  std::vector<double> centres, upper_widths, lower_widths, upper_rules, lower_rules;
  explicit FlsFlatParameters(const FlsModel& model);
  FlsParameters<double> View() const {
    return {centres.data(), upper_widths.data(), lower_widths.data(), upper_rules.data(), lower_rules.data()};
  }
};

// d y / d wbar and d y / d wlow, dense, one entry per rule.
template <typename T>
struct FlsRegressor {
  std::vector<T> upper, lower;
  explicit FlsRegressor(const FlsLayout& layout)
      : upper(static_cast<size_t>(layout.num_rules)), lower(static_cast<size_t>(layout.num_rules)) {}
};

template <typename T>
class FlsWorkspace;

namespace fls_internal {

// The active MFs of one side of the footprint (upper or lower), for every input. Slots are contiguous:
// input i owns slots first[i] .. first[i] + count[i] - 1.
template <typename T>
struct ActiveSide {
  std::vector<int> first, count;  // [input]
  std::vector<int> index;         // [slot] MF index within its input
  std::vector<T> distance;        // [slot] |x - c|, then normalised by the width: in [0, 1)
  std::vector<T> value;           // [slot][level] membership
  std::vector<T> sum;             // [input][level] sum of the input's memberships
  std::vector<T> numerator;       // [level] sum over the spanned rules of firing * consequent
  int total = 0;                  // slots in use

  void Resize(int n, int num_mfs, int nq) {
    first.assign(static_cast<size_t>(n), 0);
    count.assign(static_cast<size_t>(n), 0);
    index.assign(static_cast<size_t>(num_mfs), 0);
    distance.assign(static_cast<size_t>(PaddedCount(num_mfs)), T(0.0));  // UnitPowers reads whole chunks
    value.assign(static_cast<size_t>(PaddedCount(num_mfs) * nq), T(0.0));  // whole chunks (TransposeChunk)
    sum.assign(static_cast<size_t>(n * nq), T(0.0));
    numerator.assign(static_cast<size_t>(nq), T(0.0));
  }
};

template <typename T, int kLevels, typename Math>
T EvaluateKernel(const FlsLayout& layout, const FlsParameters<T>& p, const T* x, FlsWorkspace<T>* ws,
                 FlsRegressor<T>* regressor);

// Lanes per slot for the level arrays: up to 2 levels as they are, more padded to 4 or 8 (padding lanes have
// membership 0), so that a per-level loop is whole vector registers.
inline int LevelLanes(int num_levels) {
  return num_levels <= 2 ? num_levels : num_levels <= 4 ? 4 : num_levels <= 8 ? 8 : num_levels;
}

// x clamped to [min_j c_j, max_j c_j]. Doubles compare values and return one; other scalars (Jets) track
// indices and return a reference to x or to a centre, to avoid copying derivative vectors.
template <typename T>
using ClampResult = std::conditional_t<std::is_floating_point<T>::value, T, const T&>;

template <typename T>
inline ClampResult<T> ClampToCentres(const T& x, const T* c, int count) {
  if constexpr (std::is_floating_point<T>::value) {
    T lo = c[0], hi = c[0];
    for (int j = 1; j < count; ++j) {
      lo = c[j] < lo ? c[j] : lo;
      hi = hi < c[j] ? c[j] : hi;
    }
    return x < lo ? lo : (hi < x ? hi : x);
  } else {
    int j_lo = 0, j_hi = 0;
    for (int j = 1; j < count; ++j) {
      j_lo = c[j] < c[j_lo] ? j : j_lo;
      j_hi = c[j_hi] < c[j] ? j : j_hi;
    }
    return x < c[j_lo] ? c[j_lo] : (c[j_hi] < x ? c[j_hi] : x);
  }
}

}  // namespace fls_internal

template <typename T>
class FlsWorkspace {
 public:
  explicit FlsWorkspace(const FlsLayout& layout)
      : num_inputs_(layout.NumInputs()),
        num_levels_(layout.NumLevels()),
        lanes_(std::is_floating_point<T>::value ? fls_internal::LevelLanes(num_levels_) : num_levels_) {
    const int num_mfs = layout.NumMfsTotal();
    upper_.Resize(num_inputs_, num_mfs, lanes_);
    lower_.Resize(num_inputs_, num_mfs, lanes_);
    ones_row_.assign(static_cast<size_t>(PaddedCount(num_mfs)), T(1.0));
    power_scratch_.assign(static_cast<size_t>(UnitPowerScratchSize(layout.upper_powers, num_mfs) +
                                              UnitPowerScratchSize(layout.lower_powers, num_mfs)),
                          T(0.0));
    upper_rows_.assign(static_cast<size_t>(lanes_), ones_row_.data());
    lower_rows_.assign(static_cast<size_t>(lanes_), ones_row_.data());
    const int max_mfs = layout.MaxMfsPerInput();
    upper_candidate_.assign(static_cast<size_t>(max_mfs), T(0.0));
    lower_candidate_.assign(static_cast<size_t>(max_mfs), T(0.0));
    prefix_.assign(static_cast<size_t>((num_inputs_ + 1) * lanes_), T(0.0));
    level_scratch_.assign(static_cast<size_t>(4 * lanes_), T(0.0));
  }

  std::int64_t zero_denominators = 0;  // evaluations that met a zero denominator (y = 0 there)
  std::int64_t evaluations = 0;        // since construction (or the caller's last reset)

 private:
  template <typename S, int kLevels, typename Math>
  friend S fls_internal::EvaluateKernel(const FlsLayout&, const FlsParameters<S>&, const S*, FlsWorkspace<S>*,
                                        FlsRegressor<S>*);

  int num_inputs_, num_levels_;
  int lanes_;  // per-slot stride of the level arrays: num_levels_, padded for doubles (see LevelLanes)
  fls_internal::ActiveSide<T> upper_, lower_;
  std::vector<T> power_scratch_;                      // UnitPowers rows of both sides
  std::vector<const T*> upper_rows_, lower_rows_;     // [lane] row of d^p, for level counts not fixed
  std::vector<T> ones_row_;                           // d^p of a padding lane: membership 1 - 1 = 0
  std::vector<T> upper_candidate_, lower_candidate_;  // [MF of one input] normalised distances
  std::vector<T> prefix_;         // [depth][lane], for level counts not fixed at compile time
  std::vector<T> level_scratch_;  // 4 x [lane], likewise
};

namespace fls_internal {

#if defined(__clang__) || (defined(__GNUC__) && __GNUC__ >= 12)
#define T3TUNE_HAVE_SHUFFLEVECTOR 1
// value[s * 8 + q] = 1 - rows[q][s] for the 8 slots s of one chunk and 8 lanes q: an 8 x 8 transpose by
// four 4 x 4 register transposes (8 shuffles each). The compiler's own vectorisation of the scalar loop
// needed about 6x the instructions. rows[q] must hold 8 readable values.
inline void TransposeChunk(const double* const* rows, double* value) {
  typedef double V4 __attribute__((vector_size(32), aligned(8)));
  const V4 one = {1.0, 1.0, 1.0, 1.0};
  for (int qb = 0; qb < 8; qb += 4) {
    for (int sb = 0; sb < 8; sb += 4) {
      V4 a, b, c, d;  // (no helper returning a V4: that changes the ABI where AVX is off)
      __builtin_memcpy(&a, rows[qb] + sb, sizeof a);
      __builtin_memcpy(&b, rows[qb + 1] + sb, sizeof b);
      __builtin_memcpy(&c, rows[qb + 2] + sb, sizeof c);
      __builtin_memcpy(&d, rows[qb + 3] + sb, sizeof d);
      const V4 t0 = __builtin_shufflevector(a, b, 0, 4, 2, 6), t1 = __builtin_shufflevector(a, b, 1, 5, 3, 7);
      const V4 t2 = __builtin_shufflevector(c, d, 0, 4, 2, 6), t3 = __builtin_shufflevector(c, d, 1, 5, 3, 7);
      const V4 col[4] = {__builtin_shufflevector(t0, t2, 0, 1, 4, 5), __builtin_shufflevector(t1, t3, 0, 1, 4, 5),
                         __builtin_shufflevector(t0, t2, 2, 3, 6, 7), __builtin_shufflevector(t1, t3, 2, 3, 6, 7)};
      for (int k = 0; k < 4; ++k) {
        const V4 m = one - col[k];
        __builtin_memcpy(value + (sb + k) * 8 + qb, &m, sizeof m);
      }
    }
  }
}
#endif

// For every combination of active slots of inputs i..n-2 (last input fastest), with
// prefix'[q] = prefix[q] * prod value_k[slot_k][q], calls visit(base + sum index_k * stride_k, prefix') (the
// rule index at the last input's MF 0). Recursion depth n - 1; with the level count fixed the prefixes live in
// registers, otherwise in buffer (n * lanes values).
template <typename T, int kLevels, typename Visit>
void ForEachRulePrefix(int i, int n, int nq_dynamic, const int* rule_stride, const ActiveSide<T>& side,
                       const T* prefix, int base, T* buffer, Visit& visit) {
  const int nq = kLevels > 0 ? kLevels : nq_dynamic;  // lanes
  if (i == n - 1) {
    visit(base, prefix);
    return;
  }
  T next_local[kLevels > 0 ? kLevels : 1];
  T* next = kLevels > 0 ? next_local : buffer + (i + 1) * nq;
  const int begin = side.first[static_cast<size_t>(i)];
  const int end = begin + side.count[static_cast<size_t>(i)];
  const T* value = side.value.data();
  const int* index = side.index.data();
  for (int s = begin; s < end; ++s) {
    for (int q = 0; q < nq; ++q) next[q] = prefix[q] * value[s * nq + q];
    const int b = base + index[s] * rule_stride[i];
    if (i + 2 == n) {
      visit(b, static_cast<const T*>(next));
    } else {
      ForEachRulePrefix<T, kLevels>(i + 1, n, nq, rule_stride, side, next, b, buffer, visit);
    }
  }
}

// The evaluator. kLevels > 0 fixes the lanes per slot (LevelLanes of the distinct levels) at compile time: the
// per-level loops unroll and the accumulators stay in registers. kLevels == 0 reads it from the workspace.
// Math is the log/exp batch policy of UnitPowers.
template <typename T, int kLevels, typename Math>
T EvaluateKernel(const FlsLayout& layout, const FlsParameters<T>& p, const T* x, FlsWorkspace<T>* ws,
                 FlsRegressor<T>* regressor) {
  // Plain floating point compacts the active MFs without branches; a Jet branches (skipping the copy of an
  // inactive MF's derivatives is worth more than a mispredicted branch).
  constexpr bool kPlain = std::is_floating_point<T>::value;
  constexpr int kLocal = kLevels > 0 ? kLevels : 1;
  using std::abs;
  const int n = ws->num_inputs_;
  // nq: lanes per slot in the level arrays (kLevels when fixed: the real levels padded); nr: real levels.
  const int nq = kLevels > 0 ? kLevels : ws->lanes_;
  const int nr = ws->num_levels_;
  const bool tied = layout.type == FlsType::kT1;  // lower footprint == upper, wlow == wbar
  ActiveSide<T>& up = ws->upper_;
  ActiveSide<T>& lo = ws->lower_;
  int* up_index = up.index.data();
  int* lo_index = lo.index.data();
  T* up_dist = up.distance.data();
  T* lo_dist = lo.distance.data();
  ++ws->evaluations;

  auto fill_regressor = [&](const T& v) {
    if (regressor != nullptr) {
      std::fill(regressor->upper.begin(), regressor->upper.end(), v);
      std::fill(regressor->lower.begin(), regressor->lower.end(), v);
    }
  };

  // 1. Clamp each input; collect the MFs whose upper (and lower) support contains it: |x - c| / w < 1.
  //    Every MF's distance is computed (no data-dependent branch for doubles), then the active ones compacted.
  T* du = ws->upper_candidate_.data();
  T* dl = ws->lower_candidate_.data();
  bool any_empty = n == 0, lower_empty = false;
  int nu = 0, nl = 0;
  for (int i = 0; i < n; ++i) {
    if (!(x[i] == x[i])) {
      const T nan = T(std::numeric_limits<double>::quiet_NaN());
      fill_regressor(nan);
      return nan;
    }
    const int off = layout.mf_offset[static_cast<size_t>(i)];
    const int count = layout.mfs[static_cast<size_t>(i)];
    const T* c = p.centres + off;
    const T* wu = p.upper_widths + off;
    const T* wl = p.lower_widths + off;
    const ClampResult<T> xi = ClampToCentres(x[i], c, count);
    for (int j = 0; j < count; ++j) {
      T diff = abs(xi - c[j]);
      if (!kPlain && diff == T(0.0)) diff = T(0.0);  // |.| has no derivative at 0; SPEC takes it as 0
      du[j] = diff / wu[j];
      if (!tied) dl[j] = diff / wl[j];
    }
    const int start_u = nu, start_l = nl;
    for (int j = 0; j < count; ++j) {
      const bool in_upper = du[j] < T(1.0);
      if (kPlain || in_upper) {
        up_index[nu] = j;
        up_dist[nu] = du[j];
        nu += in_upper;
      }
    }
    if (!tied) {
      for (int j = 0; j < count; ++j) {
        const bool in_lower = dl[j] < T(1.0);
        if (kPlain || in_lower) {
          lo_index[nl] = j;
          lo_dist[nl] = dl[j];
          nl += in_lower;
        }
      }
    }
    up.first[static_cast<size_t>(i)] = start_u;
    up.count[static_cast<size_t>(i)] = nu - start_u;
    lo.first[static_cast<size_t>(i)] = start_l;
    lo.count[static_cast<size_t>(i)] = nl - start_l;
    any_empty = any_empty || nu == start_u;
    lower_empty = lower_empty || nl == start_l;
  }
  up.total = nu;
  lo.total = nl;
  if (any_empty) {
    ++ws->zero_denominators;
    fill_regressor(T(0.0));
    return T(0.0);
  }
  const bool use_lower = !tied && !lower_empty;  // else every lower firing is 0

  // 2. Memberships 1 - d^p at every level ([slot][level]) and their per-input sums (the denominator
  //    factorises over inputs).
  // Both sides' powers in one call (they share the log and exp batches).
  const T* upper_rows_local[kLocal];
  const T* lower_rows_local[kLocal];
  const T** upper_rows = kLevels > 0 ? upper_rows_local : ws->upper_rows_.data();
  const T** lower_rows = kLevels > 0 ? lower_rows_local : ws->lower_rows_.data();
  for (int q = nr; q < nq; ++q) upper_rows[q] = lower_rows[q] = ws->ones_row_.data();  // padding lanes
  {
    UnitPowerJob<T> jobs[2];
    int num_jobs = 0;
    if (!layout.upper_powers.IsIdentity()) jobs[num_jobs++] = {&layout.upper_powers, up_dist, nu, upper_rows};
    if (use_lower && !layout.lower_powers.IsIdentity()) {
      jobs[num_jobs++] = {&layout.lower_powers, lo_dist, nl, lower_rows};
    }
    if (num_jobs > 0) UnitPowers<T, Math>(jobs, num_jobs, ws->power_scratch_.data());
    if (layout.upper_powers.IsIdentity()) upper_rows[0] = up_dist;  // levels {1}: d itself
    if (layout.lower_powers.IsIdentity()) lower_rows[0] = lo_dist;
  }
  auto memberships = [&](ActiveSide<T>& side, const T* const* rows_in) {
    T* value = side.value.data();
    // A private copy of the row pointers: the originals' address went to UnitPowers, so every store to
    // value would otherwise force all of them to be reloaded.
    const T* rows_local[kLocal];
    const T* const* rows = rows_in;
    if constexpr (kLevels > 0) {
      for (int q = 0; q < kLevels; ++q) rows_local[q] = rows_in[q];
      rows = rows_local;
    }
#ifdef T3TUNE_HAVE_SHUFFLEVECTOR
    if constexpr (kLevels == 8 && std::is_same<T, double>::value) {
      // Whole chunks (rows and value are padded to them), then the per-input sums from the lanes.
      for (int c = 0; c < side.total; c += kUnitPowerChunk) {
        const double* chunk_rows[8];
        for (int q = 0; q < 8; ++q) chunk_rows[q] = rows[q] + c;
        TransposeChunk(chunk_rows, value + c * 8);
      }
      for (int i = 0; i < n; ++i) {
        T sum[8] = {};
        const int begin = side.first[static_cast<size_t>(i)];
        const int end = begin + side.count[static_cast<size_t>(i)];
        for (int s = begin; s < end; ++s) {
          for (int q = 0; q < 8; ++q) sum[q] += value[s * 8 + q];
        }
        for (int q = 0; q < 8; ++q) side.sum[static_cast<size_t>(i * 8 + q)] = sum[q];
      }
      return;
    }
#endif
    for (int i = 0; i < n; ++i) {
      T sum_local[kLocal];
      T* sum = kLevels > 0 ? sum_local : &side.sum[static_cast<size_t>(i * nq)];
      for (int q = 0; q < nq; ++q) sum[q] = T(0.0);
      const int begin = side.first[static_cast<size_t>(i)];
      const int end = begin + side.count[static_cast<size_t>(i)];
      for (int s = begin; s < end; ++s) {
        if constexpr (kLevels > 0) {
          // Through a local: a store to value may alias the rows, which would force a reload per lane.
          T v[kLocal];
          for (int q = 0; q < kLevels; ++q) v[q] = T(1.0) - rows[q][s];
          for (int q = 0; q < kLevels; ++q) {
            value[s * kLevels + q] = v[q];
            sum[q] += v[q];
          }
        } else {
          for (int q = 0; q < nq; ++q) {
            value[s * nq + q] = T(1.0) - rows[q][s];
            sum[q] += value[s * nq + q];
          }
        }
      }
      if (kLevels > 0) {
        for (int q = 0; q < nq; ++q) side.sum[static_cast<size_t>(i * nq + q)] = sum[q];
      }
    }
  };
  memberships(up, upper_rows);
  if (use_lower) memberships(lo, lower_rows);

  // 3. Numerators per level: sum over the spanned rules of firing * consequent.
  T* dyn = ws->level_scratch_.data();  // [ones | t | num | gain] when kLevels == 0
  T ones_local[kLocal];
  T* ones = kLevels > 0 ? ones_local : dyn;
  for (int q = 0; q < nq; ++q) ones[q] = T(1.0);
  const int* rule_stride = layout.rule_stride.data();
  auto accumulate = [&](ActiveSide<T>& side, const T* rules) {
    T t_local[kLocal], num_local[kLocal];
    T* t = kLevels > 0 ? t_local : dyn + nq;
    T* num = kLevels > 0 ? num_local : dyn + 2 * nq;
    for (int q = 0; q < nq; ++q) num[q] = T(0.0);
    const int first_last = side.first[static_cast<size_t>(n - 1)];
    const int last_count = side.count[static_cast<size_t>(n - 1)];
    const int* last_index = side.index.data() + first_last;
    const T* last_value = side.value.data() + first_last * nq;
    if constexpr (kLevels > 0) {
      if (n == 2) {
        // Two inputs written out, accumulators in locals whose address never escapes: they stay in
        // registers and the lane loops vectorise (through the generic walk they were reloaded per lane).
        T acc[kLocal] = {};
        const int begin = side.first[0];
        const int end = begin + side.count[0];
        const T* value = side.value.data();
        for (int s0 = begin; s0 < end; ++s0) {
          T tl[kLocal] = {};
          const int base = side.index[static_cast<size_t>(s0)] * rule_stride[0];
          for (int s = 0; s < last_count; ++s) {
            const T w = rules[base + last_index[s]];
            const T* v = last_value + s * kLevels;
            for (int q = 0; q < kLevels; ++q) tl[q] += v[q] * w;
          }
          for (int q = 0; q < kLevels; ++q) acc[q] += value[s0 * kLevels + q] * tl[q];
        }
        for (int q = 0; q < kLevels; ++q) side.numerator[static_cast<size_t>(q)] = acc[q];
        return;
      }
    }
    auto visit = [&](int base, const T* prefix) {
      for (int q = 0; q < nq; ++q) t[q] = T(0.0);
      for (int s = 0; s < last_count; ++s) {
        const T& w = rules[base + last_index[s]];
        const T* v = last_value + s * nq;
        for (int q = 0; q < nq; ++q) t[q] += v[q] * w;
      }
      for (int q = 0; q < nq; ++q) num[q] += prefix[q] * t[q];
    };
    ForEachRulePrefix<T, kLevels>(0, n, nq, rule_stride, side, ones, 0, ws->prefix_.data(), visit);
    for (int q = 0; q < nq; ++q) side.numerator[static_cast<size_t>(q)] = num[q];
  };
  accumulate(up, p.upper_rules);
  if (use_lower) accumulate(lo, p.lower_rules);

  // 4. Type reduction: y = sum_q weight_q * N_q / D_q, D_q = prod_i sum_upper_iq + prod_i sum_lower_iq.
  //    gain_q = weight_q / D_q is kept for the regressor.
  T gain_local[kLocal];
  T* gain = kLevels > 0 ? gain_local : dyn + 3 * nq;
  T y = T(0.0);
  bool zero_denominator = false;
  for (int q = nr; q < nq; ++q) gain[q] = T(0.0);
  for (int q = 0; q < nr; ++q) {
    T denominator = up.sum[static_cast<size_t>(q)];
    for (int i = 1; i < n; ++i) denominator *= up.sum[static_cast<size_t>(i * nq + q)];
    T numerator = up.numerator[static_cast<size_t>(q)];
    if (use_lower) {
      T dl = lo.sum[static_cast<size_t>(q)];
      for (int i = 1; i < n; ++i) dl *= lo.sum[static_cast<size_t>(i * nq + q)];
      denominator += dl;
      numerator += lo.numerator[static_cast<size_t>(q)];
    }
    if (denominator == T(0.0)) {  // only by underflow: every active MF has U > 0
      zero_denominator = true;
      gain[q] = T(0.0);
      continue;
    }
    gain[q] = layout.level_weight[static_cast<size_t>(q)] / denominator;
    y += gain[q] * numerator;
    // T1: the tied lower half doubles both sums; the regressor splits dy/dw evenly between the two halves.
    if (tied) gain[q] *= 0.5;
  }
  if (zero_denominator) ++ws->zero_denominators;

  // 5. Regressor: xi_l = sum_q gain_q * firing_lq, written for the spanned rules only.
  if (regressor != nullptr) {
    fill_regressor(T(0.0));
    auto spread = [&](const ActiveSide<T>& side, T* out) {
      const int first_last = side.first[static_cast<size_t>(n - 1)];
      const int last_count = side.count[static_cast<size_t>(n - 1)];
      const int* last_index = side.index.data() + first_last;
      const T* last_value = side.value.data() + first_last * nq;
      auto visit = [&](int base, const T* prefix) {
        for (int s = 0; s < last_count; ++s) {
          const T* v = last_value + s * nq;
          T xi = prefix[0] * v[0];
          for (int q = 1; q < nq; ++q) xi += prefix[q] * v[q];
          out[base + last_index[s]] = xi;
        }
      };
      ForEachRulePrefix<T, kLevels>(0, n, nq, rule_stride, side, gain, 0, ws->prefix_.data(), visit);
    };
    spread(up, regressor->upper.data());
    if (tied) {
      std::copy(regressor->upper.begin(), regressor->upper.end(), regressor->lower.begin());
    } else if (use_lower) {
      spread(lo, regressor->lower.data());
    }
  }
  return y;
}

// Dispatch on the lanes of the level arrays: fixed-size kernels up to 8 distinct levels (T1/T2: 1, one T3
// slice with al < au: 2, default T3: 6 padded to 8), the general one otherwise.
template <typename T, typename Math>
T EvaluateFlsWith(const FlsLayout& layout, const FlsParameters<T>& p, const T* x, FlsWorkspace<T>* ws,
                  FlsRegressor<T>* regressor) {
  switch (LevelLanes(layout.NumLevels())) {
    case 1: return EvaluateKernel<T, 1, Math>(layout, p, x, ws, regressor);
    case 2: return EvaluateKernel<T, 2, Math>(layout, p, x, ws, regressor);
    case 4: return EvaluateKernel<T, 4, Math>(layout, p, x, ws, regressor);
    case 8: return EvaluateKernel<T, 8, Math>(layout, p, x, ws, regressor);
    default: return EvaluateKernel<T, 0, Math>(layout, p, x, ws, regressor);
  }
}

}  // namespace fls_internal

// y of the FLS at x (one value per input); fills *regressor when given. Any scalar (ceres::Jet for
// identification); see the top of this file for what is computed.
template <typename T>
T EvaluateFls(const FlsLayout& layout, const FlsParameters<T>& p, const T* x, FlsWorkspace<T>* ws,
              FlsRegressor<T>* regressor = nullptr) {
  // Jets (and other scalars) use the general-level kernel only: it keeps compile times down and the cost of a
  // Jet evaluation is in its derivative arithmetic, not in loop overhead.
  return fls_internal::EvaluateKernel<T, 0, StdBatchMath>(layout, p, x, ws, regressor);
}

// The double overload (chosen over the template for double arguments): the same kernel, compiled in
// fls_evaluator.cpp for AVX2 / AVX-512 where the CPU has them, with vectorised log and exp.
double EvaluateFls(const FlsLayout& layout, const FlsParameters<double>& p, const double* x,
                   FlsWorkspace<double>* ws, FlsRegressor<double>* regressor = nullptr);

// Convenience for double evaluation of one model: owns the layout, flat parameters and a workspace.
// Not thread-safe; make one per thread (the model itself is shared read-only).
class FlsEvaluator {
 public:
  explicit FlsEvaluator(const FlsModel& model);
  double Evaluate(const double* x) { return EvaluateFls(layout_, params_.View(), x, &workspace_); }
  double Evaluate(const double* x, FlsRegressor<double>* regressor) {
    return EvaluateFls(layout_, params_.View(), x, &workspace_, regressor);
  }
  const FlsLayout& layout() const { return layout_; }
  FlsFlatParameters& parameters() { return params_; }  // e.g. to adapt consequents in place
  const FlsWorkspace<double>& workspace() const { return workspace_; }

 private:
  FlsLayout layout_;
  FlsFlatParameters params_;
  FlsWorkspace<double> workspace_;
};

}  // namespace t3tune
