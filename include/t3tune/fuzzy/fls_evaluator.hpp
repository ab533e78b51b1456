// Evaluation of a T1/T2/T3 FLS (docs/definitions.md#the-fuzzy-system), written once for any scalar so that ceres::Jet
// flows through it (identification) and plain doubles run fast (rollouts, eval).
//
//   FlsLayout layout(model);
//   FlsWorkspace<double> ws(layout);                     // reusable; no allocation per evaluation
//   FlsFlatParameters flat(model);                       // or arrays of Jets packed the same way
//   FlsRegressor<double> reg(layout);                    // optional
//   double y = EvaluateFls(layout, flat.View(), x, &ws, &reg);   // x: one value per input
//
// What is computed (docs/definitions.md#the-fuzzy-system): each input clamped to [min_j c_ij, max_j c_ij]; memberships
// U_a = 1 - min(1, |x - c| / wu)^(1/a), L_a = 1 - min(1, |x - c| / wl)^a at every distinct slice level;
// product firing over the full grid (last input fastest); per level F_a = sum_l (Ubar wbar + Llow wlow) /
// sum_l (Ubar + Llow); y = sum_k (au_k F_au_k + al_k F_al_k) / sum_k (au_k + al_k).
//
// How: only MFs whose support contains the input are visited (|x - c| < w), and only the rules they span;
// the denominator factorises over inputs (sum_l prod_i = prod_i sum_j); powers come from the layout's
// UnitPowerPlan (one log per distance at most, both footprint sides in one batch). T1 (layout.type == kT1)
// ignores the lower arrays and computes the upper footprint once: with wl == wu and wlow == wbar the definition
// formula reduces to sum Ubar wbar / sum Ubar. One kernel (EvaluateKernel) does all of it for any scalar; for
// double it is instantiated with the level count fixed (1, 2, 4 or 8 lanes, padded with zero memberships) and
// compiled once per backend, with the same bits on each (fls_evaluator.cpp); Jets use the general kernel.
// On AVX-512, T1 / T2 on two inputs of at most 8 MFs each take a dense kernel instead (same bits).
// docs/evaluator.md has the measured costs.
//
// Conventions:
// - Parameter arrays are flat: centres/upper_widths/lower_widths have layout.NumMfsTotal() entries (input i's
//   MFs start at layout.mf_offset[i]); the rule vectors have layout.num_rules entries. For T1 pass the same
//   arrays for upper and lower (the lower ones are not read).
// - Regressor: y = reg.upper . wbar + reg.lower . wlow exactly (xi_u, xi_l of docs/definitions.md). For T1 both halves are
//   equal (each is half of dy/dw of the tied consequent w = wbar = wlow).
// - Zero denominator (the clamped input falls in a gap of the upper supports): that level contributes 0, y = 0,
//   the regressor is 0, and ws->zero_denominators counts the evaluation once.
// - A NaN input gives y = NaN (and a NaN regressor): NaN is propagated, never turned into a number.
// - Derivatives: at |x - c| == 0 the membership's derivative is taken as 0 (the definition's convention), so Jets never see NaN.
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

// d y / d wbar and d y / d wlow, dense, one entry per rule parameter (layout.NumRuleParameters(): one per rule,
// or for first-order consequents rule l's xi times (1, x_1, .., x_n) of the clamped inputs at l * (n + 1)).
template <typename T>
struct FlsRegressor {
  std::vector<T> upper, lower;
  explicit FlsRegressor(const FlsLayout& layout) : FlsRegressor(layout.NumRuleParameters()) {}
  explicit FlsRegressor(int entries) : upper(static_cast<size_t>(entries)), lower(static_cast<size_t>(entries)) {}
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
  std::vector<T> diff, width;     // [slot] |x - c| and the MF's width (diff < width): d = diff / width
  std::vector<T> value;           // [slot][level] membership
  std::vector<T> sum;             // [input][level] sum of the input's memberships
  std::vector<T> numerator;       // [level] sum over the spanned rules of firing * consequent
  int total = 0;                  // slots in use

  void Resize(int n, int num_mfs, int nq) {
    // Chunks are read whole (finite padding); a policy's CompactTwoInputs writes two whole rows.
    const size_t slots = static_cast<size_t>(std::max(PaddedCount(num_mfs), 2 * kUnitPowerChunk));
    first.assign(static_cast<size_t>(n), 0);
    count.assign(static_cast<size_t>(n), 0);
    index.assign(slots, 0);
    diff.assign(slots, T(0.0));
    width.assign(slots, T(1.0));
    value.assign(static_cast<size_t>(PaddedCount(num_mfs) * nq), T(0.0));  // whole chunks (TransposeChunk)
    sum.assign(static_cast<size_t>(n * nq), T(0.0));
    numerator.assign(static_cast<size_t>(nq), T(0.0));
  }
};

template <typename T, int kLevels, typename Math>
T EvaluateKernel(const FlsLayout& layout, const FlsParameters<T>& p, const T* x, FlsWorkspace<T>* ws,
                 FlsRegressor<T>* regressor);

template <typename T, typename Math>
T EvaluateFirstOrder(const FlsLayout& layout, const FlsParameters<T>& p, const T* x, FlsWorkspace<T>* ws,
                     FlsRegressor<T>* regressor);

// Whether a batch policy has CompactTwoInputs(x, c, w, mfs, diff, width, index, count): stage 1 for one
// footprint side of two inputs with at most kUnitPowerChunk MFs each, in registers (avx512_math.hpp).
template <typename Math, typename = void>
struct HasTwoInputCompaction : std::false_type {};
template <typename Math>
struct HasTwoInputCompaction<Math, std::void_t<decltype(&Math::CompactTwoInputs)>> : std::true_type {};

// Every entry of both regressor halves set to v (NaN input, zero denominator), when there is a regressor.
template <typename T>
void FillRegressor(FlsRegressor<T>* regressor, const T& v) {
  if (regressor != nullptr) {
    std::fill(regressor->upper.begin(), regressor->upper.end(), v);
    std::fill(regressor->lower.begin(), regressor->lower.end(), v);
  }
}

// Slots whose powers are computed together: a whole vector batch for doubles, one at a time for Jets (their
// derivative vectors make a wide chunk a large copy for nothing).
template <typename T>
constexpr int PowerChunk() {
  return std::is_floating_point<T>::value ? kUnitPowerChunk : 1;
}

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
    const int chunk = fls_internal::PowerChunk<T>();
    power_scratch_.assign(
        static_cast<size_t>((layout.upper_powers.NumRows() + layout.lower_powers.NumRows()) * chunk), T(0.0));
    weight_.assign(static_cast<size_t>(lanes_), T(0.0));  // padding lanes weigh 0
    keep_.assign(static_cast<size_t>(2 * chunk), T(1.0));
    for (int q = 0; q < num_levels_; ++q) {
      weight_[static_cast<size_t>(q)] = T(layout.level_weight[static_cast<size_t>(q)]);
    }
    prefix_.assign(static_cast<size_t>((num_inputs_ + 1) * lanes_), T(0.0));
    level_scratch_.assign(static_cast<size_t>(4 * lanes_), T(0.0));
    if (layout.FirstOrder()) {
      rule_value_upper_.assign(static_cast<size_t>(layout.num_rules), T(0.0));
      rule_value_lower_.assign(static_cast<size_t>(layout.num_rules), T(0.0));
      clamped_.assign(static_cast<size_t>(num_inputs_), T(0.0));
      rule_regressor_ = FlsRegressor<T>(layout.num_rules);
    }
  }

  std::int64_t zero_denominators = 0;  // evaluations that met a zero denominator (y = 0 there)
  std::int64_t evaluations = 0;        // since construction (or the caller's last reset)

 private:
  template <typename S, int kLevels, typename Math>
  friend S fls_internal::EvaluateKernel(const FlsLayout&, const FlsParameters<S>&, const S*, FlsWorkspace<S>*,
                                        FlsRegressor<S>*);

  template <typename S, typename Math>
  friend S fls_internal::EvaluateFirstOrder(const FlsLayout&, const FlsParameters<S>&, const S*, FlsWorkspace<S>*,
                                            FlsRegressor<S>*);

  int num_inputs_, num_levels_;
  int lanes_;  // per-slot stride of the level arrays: num_levels_, padded for doubles (see LevelLanes)
  fls_internal::ActiveSide<T> upper_, lower_;
  std::vector<T> power_scratch_;  // both power plans' rows for one chunk of slots (RunUnitPowerPlan)
  std::vector<T> weight_;         // [lane] level_weight, 0 on padding lanes
  std::vector<T> keep_;           // [side][chunk slot] 0 where d == 0 (power 0), else 1
  std::vector<T> prefix_;         // [depth][lane], for level counts not fixed at compile time
  std::vector<T> level_scratch_;  // 4 x [lane], likewise
  // First-order consequents only: each rule's consequent values at the clamped inputs, and the regressor of
  // those values (one entry per rule) before it is spread over the terms.
  std::vector<T> rule_value_upper_, rule_value_lower_, clamped_;
  FlsRegressor<T> rule_regressor_{0};
};

namespace fls_internal {

#if defined(__clang__) || (defined(__GNUC__) && __GNUC__ >= 12)
#define T3TUNE_HAVE_SHUFFLEVECTOR 1
typedef double V8d __attribute__((vector_size(64), aligned(8)));
typedef long long V8i __attribute__((vector_size(64), aligned(8)));

// value[s * 8 + q] = 1 - power[q][s] for the 8 slots s of one chunk and 8 lanes q: an 8 x 8 register
// transpose (24 two-source shuffles), written as whole 8-lane rows, the width the rule walk reads them in (a
// narrower store under a wider load does not forward). (No helper returning a vector: that changes the ABI
// where AVX is off.)
inline void TransposeChunk(const V8d* power, double* value) {
  V8d u[8], v[8];
  for (int i = 0; i < 4; ++i) {
    u[2 * i] = __builtin_shufflevector(power[2 * i], power[2 * i + 1], 0, 8, 2, 10, 4, 12, 6, 14);
    u[2 * i + 1] = __builtin_shufflevector(power[2 * i], power[2 * i + 1], 1, 9, 3, 11, 5, 13, 7, 15);
  }
  for (int h = 0; h < 8; h += 4) {
    v[h + 0] = __builtin_shufflevector(u[h + 0], u[h + 2], 0, 1, 8, 9, 4, 5, 12, 13);
    v[h + 1] = __builtin_shufflevector(u[h + 0], u[h + 2], 2, 3, 10, 11, 6, 7, 14, 15);
    v[h + 2] = __builtin_shufflevector(u[h + 1], u[h + 3], 0, 1, 8, 9, 4, 5, 12, 13);
    v[h + 3] = __builtin_shufflevector(u[h + 1], u[h + 3], 2, 3, 10, 11, 6, 7, 14, 15);
  }
  // Slot s sits in v[pair(s)]'s low or high half: slots 0, 4 <- v0, v4; 1, 5 <- v2, v6; 2, 6 <- v1, v5; ...
  const V8d col[8] = {__builtin_shufflevector(v[0], v[4], 0, 1, 2, 3, 8, 9, 10, 11),
                      __builtin_shufflevector(v[2], v[6], 0, 1, 2, 3, 8, 9, 10, 11),
                      __builtin_shufflevector(v[1], v[5], 0, 1, 2, 3, 8, 9, 10, 11),
                      __builtin_shufflevector(v[3], v[7], 0, 1, 2, 3, 8, 9, 10, 11),
                      __builtin_shufflevector(v[0], v[4], 4, 5, 6, 7, 12, 13, 14, 15),
                      __builtin_shufflevector(v[2], v[6], 4, 5, 6, 7, 12, 13, 14, 15),
                      __builtin_shufflevector(v[1], v[5], 4, 5, 6, 7, 12, 13, 14, 15),
                      __builtin_shufflevector(v[3], v[7], 4, 5, 6, 7, 12, 13, 14, 15)};
  for (int k = 0; k < 8; ++k) {
    const V8d m = 1.0 - col[k];
    __builtin_memcpy(value + k * 8, &m, sizeof m);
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
  ++ws->evaluations;

  // 1. Clamp each input; collect the MFs whose upper (and lower) support contains it: |x - c| < w. Doubles
  //    store every MF and advance the slot count by the test (no data-dependent branch); the division by the
  //    width waits for stage 2, where it is one vector operation per chunk (except for T1 / T2, below).
  int* up_index = up.index.data();
  int* lo_index = lo.index.data();
  T* up_diff = up.diff.data();
  T* up_width = up.width.data();
  T* lo_diff = lo.diff.data();
  T* lo_width = lo.width.data();
  bool any_empty = n == 0, lower_empty = false;
  int nu = 0, nl = 0;
  // A side whose only exponent is 1 (T1, T2) has its membership 1 - d right here: a scalar division per MF
  // costs less than stage 2's round trip through the slot arrays (T1 about 10 % faster, same bits).
  const bool direct_up = kPlain && kLevels == 1 && layout.upper_powers.IsIdentity();
  const bool direct_lo = kPlain && kLevels == 1 && layout.lower_powers.IsIdentity();
  T* up_value = up.value.data();
  T* lo_value = lo.value.data();
  for (int i = 0; i < n; ++i) {
    if (!(x[i] == x[i])) {
      const T nan = T(std::numeric_limits<double>::quiet_NaN());
      FillRegressor(regressor, nan);
      return nan;
    }
  }
  // Two small inputs on AVX-512: the compaction in registers, rows stored whole (same slots as the loop below).
  bool compacted = false;
  if constexpr (kPlain && HasTwoInputCompaction<Math>::value) {
    compacted = n == 2 && !direct_up && !direct_lo && std::max(layout.mfs[0], layout.mfs[1]) <= kUnitPowerChunk;
    if (compacted) {
      const int* mfs = layout.mfs.data();
      const T xi[2] = {ClampToCentres(x[0], p.centres, mfs[0]), ClampToCentres(x[1], p.centres + mfs[0], mfs[1])};
      Math::CompactTwoInputs(xi, p.centres, p.upper_widths, mfs, up_diff, up_width, up_index, up.count.data());
      if (!tied) {
        Math::CompactTwoInputs(xi, p.centres, p.lower_widths, mfs, lo_diff, lo_width, lo_index, lo.count.data());
      }
    }
  }
  for (int i = 0; i < n && !compacted; ++i) {
    const int off = layout.mf_offset[static_cast<size_t>(i)];
    const int count = layout.mfs[static_cast<size_t>(i)];
    const T* c = p.centres + off;
    const T* wu = p.upper_widths + off;
    const T* wl = p.lower_widths + off;
    const ClampResult<T> xi = ClampToCentres(x[i], c, count);
    const int start_u = nu, start_l = nl;
    for (int j = 0; j < count; ++j) {
      T diff = abs(xi - c[j]);
      if constexpr (kPlain) {
        up_index[nu] = j;
        if (direct_up) {
          up_value[nu] = T(1.0) - diff / wu[j];
        } else {
          up_diff[nu] = diff;
          up_width[nu] = wu[j];
        }
        nu += diff < wu[j];
        if (!tied) {
          lo_index[nl] = j;
          if (direct_lo) {
            lo_value[nl] = T(1.0) - diff / wl[j];
          } else {
            lo_diff[nl] = diff;
            lo_width[nl] = wl[j];
          }
          nl += diff < wl[j];
        }
      } else {
        if (diff == T(0.0)) diff = T(0.0);  // |.| has no derivative at 0; the definition takes it as 0
        if (diff < wu[j]) {
          up_index[nu] = j;
          up_diff[nu] = diff;
          up_width[nu] = wu[j];
          ++nu;
        }
        if (!tied && diff < wl[j]) {
          lo_index[nl] = j;
          lo_diff[nl] = diff;
          lo_width[nl] = wl[j];
          ++nl;
        }
      }
    }
    up.count[static_cast<size_t>(i)] = nu - start_u;
    lo.count[static_cast<size_t>(i)] = nl - start_l;
  }
  // Input i's slots follow input i - 1's.
  nu = nl = 0;
  for (int i = 0; i < n; ++i) {
    up.first[static_cast<size_t>(i)] = nu;
    lo.first[static_cast<size_t>(i)] = nl;
    nu += up.count[static_cast<size_t>(i)];
    nl += lo.count[static_cast<size_t>(i)];
    any_empty = any_empty || up.count[static_cast<size_t>(i)] == 0;
    lower_empty = lower_empty || lo.count[static_cast<size_t>(i)] == 0;
  }
  up.total = nu;
  lo.total = nl;
  if (any_empty) {
    ++ws->zero_denominators;
    FillRegressor(regressor, T(0.0));
    return T(0.0);
  }
  const bool use_lower = !tied && !lower_empty;  // else every lower firing is 0

  // 2. Memberships 1 - d^p at every level ([slot][lane]), a chunk of slots at a time, and their per-input
  //    sums (the denominator factorises over inputs). The two sides' power chains are independent and
  //    long (log, then exp): both are started before either is read, so that the CPU overlaps them.
  constexpr int kChunk = PowerChunk<T>();
  // The plans' rows for one chunk, upper then lower: row r of a side at rows[r * kChunk + k].
  T* const rows_up = ws->power_scratch_.data();
  T* const rows_lo = rows_up + layout.upper_powers.NumRows() * kChunk;
  T* const keep_up = ws->keep_.data();  // [chunk slot] 0 where d == 0, else 1
  T* const keep_lo = keep_up + kChunk;
  // d = diff / width, then the plan. At d == 0 (x on a centre) the power is 0 with derivative 0 (the definition's convention): row 0
  // gets 1 there, so that log stays finite, and keep = 0 multiplies the powers to an exact 0.
  auto powers = [&](const ActiveSide<T>& side, const UnitPowerPlan& plan, int c, T* rows, T* keep) {
#ifdef T3TUNE_HAVE_SHUFFLEVECTOR
    if constexpr (kChunk == 8 && std::is_same<T, double>::value) {
      // In explicit 8-wide vectors: the compiler's own vectorisation left scalar pieces and narrow stores.
      V8d num, den;
      __builtin_memcpy(&num, side.diff.data() + c, sizeof num);
      __builtin_memcpy(&den, side.width.data() + c, sizeof den);
      const V8d d = num / den;
      const V8d one = {1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0};
      const V8i zero = d == 0.0;
      const V8d keep_v = (V8d)((V8i)one & ~zero);
      const V8d safe = d + (V8d)((V8i)one & zero);
      __builtin_memcpy(keep, &keep_v, sizeof keep_v);
      __builtin_memcpy(rows, &safe, sizeof safe);
    } else
#endif
    {
      for (int k = 0; k < kChunk; ++k) {
        const T d = side.diff[static_cast<size_t>(c + k)] / side.width[static_cast<size_t>(c + k)];
        const bool zero = d == T(0.0);
        keep[k] = T(static_cast<double>(!zero));
        rows[k] = d + T(static_cast<double>(zero));
      }
    }
    if (!plan.IsIdentity()) RunUnitPowerPlan<T, Math, kChunk>(plan, rows, kChunk);
  };
  // value[slot][q] = 1 - power_q (real lanes), 0 (padding lanes).
  auto values = [&](ActiveSide<T>& side, const UnitPowerPlan& plan, int c, const T* rows, const T* keep) {
    T* value = side.value.data();
    const int* out_row = plan.output_row().data();
#ifdef T3TUNE_HAVE_SHUFFLEVECTOR
    if constexpr (kLevels == 8 && kChunk == 8 && std::is_same<T, double>::value) {
      const V8d one = {1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0};
      V8d keep_v, power[8];
      __builtin_memcpy(&keep_v, keep, sizeof keep_v);
      for (int q = 0; q < 8; ++q) {
        if (q < nr) {
          __builtin_memcpy(&power[q], rows + out_row[q] * kChunk, sizeof power[q]);
          power[q] *= keep_v;
        } else {
          power[q] = one;  // padding lane: power 1, membership 0
        }
      }
      TransposeChunk(power, value + c * 8);
      return;
    }
#endif
    for (int q = 0; q < nq; ++q) {
      if (q < nr) {
        const T* row = rows + out_row[q] * kChunk;
        for (int k = 0; k < kChunk; ++k) value[(c + k) * nq + q] = T(1.0) - row[k] * keep[k];
      } else {
        for (int k = 0; k < kChunk; ++k) value[(c + k) * nq + q] = T(0.0);
      }
    }
  };
  const int total = std::max(up.total, use_lower ? lo.total : 0);
  for (int c = 0; c < total; c += kChunk) {
    const bool in_up = !direct_up && c < up.total;
    const bool in_lo = !direct_lo && use_lower && c < lo.total;
    if (in_up) powers(up, layout.upper_powers, c, rows_up, keep_up);
    if (in_lo) powers(lo, layout.lower_powers, c, rows_lo, keep_lo);
    if (in_up) values(up, layout.upper_powers, c, rows_up, keep_up);
    if (in_lo) values(lo, layout.lower_powers, c, rows_lo, keep_lo);
  }
  auto sums = [&](ActiveSide<T>& side) {
    const T* value = side.value.data();
    for (int i = 0; i < n; ++i) {
      T sum_local[kLocal];
      T* sum = kLevels > 0 ? sum_local : &side.sum[static_cast<size_t>(i * nq)];
      for (int q = 0; q < nq; ++q) sum[q] = T(0.0);
      const int begin = side.first[static_cast<size_t>(i)];
      const int end = begin + side.count[static_cast<size_t>(i)];
      for (int s = begin; s < end; ++s) {
        for (int q = 0; q < nq; ++q) sum[q] += value[s * nq + q];
      }
      if (kLevels > 0) {
        for (int q = 0; q < nq; ++q) side.sum[static_cast<size_t>(i * nq + q)] = sum[q];
      }
    }
  };
  sums(up);
  if (use_lower) sums(lo);

  // 3. Numerators per level: sum over the spanned rules of firing * consequent. Up to two inputs the walk's
  //    multiply-adds are fused (Math::MulAdd), with three or more they round twice: the operations the
  //    AVX-512 build performed when the committed numbers were computed (its recursion over inputs was not
  //    inlined, so compiled without FMA), kept on every backend so that those numbers did not move.
  const bool fused_walk = n <= 2;
  // When kLevels == 0: [ones | t | num | gain] here; stage 4 reuses the first three for den, num_total and
  // den_lower once the rule walks are done.
  T* dyn = ws->level_scratch_.data();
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
            for (int q = 0; q < kLevels; ++q) tl[q] = Math::MulAdd(v[q], w, tl[q]);
          }
          for (int q = 0; q < kLevels; ++q) acc[q] = Math::MulAdd(value[s0 * kLevels + q], tl[q], acc[q]);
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
        if (fused_walk) {
          for (int q = 0; q < nq; ++q) t[q] = Math::MulAdd(v[q], w, t[q]);
        } else {
          for (int q = 0; q < nq; ++q) t[q] += v[q] * w;
        }
      }
      if (fused_walk) {
        for (int q = 0; q < nq; ++q) num[q] = Math::MulAdd(prefix[q], t[q], num[q]);
      } else {
        for (int q = 0; q < nq; ++q) num[q] += prefix[q] * t[q];
      }
    };
    ForEachRulePrefix<T, kLevels>(0, n, nq, rule_stride, side, ones, 0, ws->prefix_.data(), visit);
    for (int q = 0; q < nq; ++q) side.numerator[static_cast<size_t>(q)] = num[q];
  };
  accumulate(up, p.upper_rules);
  if (use_lower) accumulate(lo, p.lower_rules);

  // 4. Type reduction: y = sum_q weight_q * N_q / D_q, D_q = prod_i sum_upper_iq + prod_i sum_lower_iq.
  //    gain_q = weight_q / D_q is kept for the regressor. Lane-wise (padding lanes: D = 0, weight 0, gain 0);
  //    y is summed over the real levels in order.
  T gain_local[kLocal], den_local[kLocal], num_total_local[kLocal];
  T* gain = kLevels > 0 ? gain_local : dyn + 3 * nq;
  T* den = kLevels > 0 ? den_local : dyn;
  T* num_total = kLevels > 0 ? num_total_local : dyn + nq;
  const T* weight = ws->weight_.data();
  for (int q = 0; q < nq; ++q) {
    den[q] = up.sum[static_cast<size_t>(q)];
    num_total[q] = up.numerator[static_cast<size_t>(q)];
  }
  for (int i = 1; i < n; ++i) {
    for (int q = 0; q < nq; ++q) den[q] *= up.sum[static_cast<size_t>(i * nq + q)];
  }
  if (use_lower) {
    T den_lower_local[kLocal];
    T* den_lower = kLevels > 0 ? den_lower_local : dyn + 2 * nq;
    for (int q = 0; q < nq; ++q) den_lower[q] = lo.sum[static_cast<size_t>(q)];
    for (int i = 1; i < n; ++i) {
      for (int q = 0; q < nq; ++q) den_lower[q] *= lo.sum[static_cast<size_t>(i * nq + q)];
    }
    for (int q = 0; q < nq; ++q) {
      den[q] += den_lower[q];
      num_total[q] += lo.numerator[static_cast<size_t>(q)];
    }
  }
  // A zero D_q happens only by underflow (every active MF has U > 0): that level contributes 0.
  for (int q = 0; q < nq; ++q) {
    const bool zero = den[q] == T(0.0);
    gain[q] = weight[q] / (zero ? T(1.0) : den[q]);
    gain[q] = zero ? T(0.0) : gain[q];
  }
  bool zero_denominator = false;
  T y = T(0.0);
  for (int q = 0; q < nr; ++q) {
    zero_denominator = zero_denominator || den[q] == T(0.0);
    y = Math::MulAdd(gain[q], num_total[q], y);
  }
  if (zero_denominator) ++ws->zero_denominators;
  // T1: the tied lower half doubles both sums; the regressor splits dy/dw evenly between the two halves.
  if (tied) {
    for (int q = 0; q < nq; ++q) gain[q] *= 0.5;
  }

  // 5. Regressor: xi_l = sum_q gain_q * firing_lq, written for the spanned rules only.
  if (regressor != nullptr) {
    FillRegressor(regressor, T(0.0));
    auto spread = [&](const ActiveSide<T>& side, T* out) {
      const int first_last = side.first[static_cast<size_t>(n - 1)];
      const int last_count = side.count[static_cast<size_t>(n - 1)];
      const int* last_index = side.index.data() + first_last;
      const T* last_value = side.value.data() + first_last * nq;
      auto visit = [&](int base, const T* prefix) {
        for (int s = 0; s < last_count; ++s) {
          const T* v = last_value + s * nq;
          T xi;
          if (fused_walk) {  // prefix[0] v[0] + prefix[1] v[1] fused, then each further lane fused in order
            xi = nq == 1 ? prefix[0] * v[0] : Math::MulAdd(prefix[0], v[0], prefix[1] * v[1]);
            for (int q = 2; q < nq; ++q) xi = Math::MulAdd(prefix[q], v[q], xi);
          } else {
            xi = prefix[0] * v[0];
            for (int q = 1; q < nq; ++q) xi += prefix[q] * v[q];
          }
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

// First-order consequents: the rule values w_l = c0_l + sum_j c_lj x_j at the clamped inputs (every rule: a
// few multiply-adds each, small beside the memberships), then the constant-consequent kernel on those values.
// y stays linear in the terms: d y / d c_lj = xi_l x_j. With all slopes 0 the values are the c0 exactly, so
// y has the bits of the constant model through the same kernel. One path for every scalar and CPU (the
// general kernel with Math's log/exp).
template <typename T, typename Math>
T EvaluateFirstOrder(const FlsLayout& layout, const FlsParameters<T>& p, const T* x, FlsWorkspace<T>* ws,
                     FlsRegressor<T>* regressor) {
  const int n = layout.NumInputs(), m = layout.num_rules, terms = layout.consequent_terms;
  const bool tied = layout.type == FlsType::kT1;
  T* xc = ws->clamped_.data();
  for (int i = 0; i < n; ++i) {
    const int off = layout.mf_offset[static_cast<size_t>(i)];
    xc[i] = ClampToCentres(x[i], p.centres + off, layout.mfs[static_cast<size_t>(i)]);
  }
  auto values = [&](const T* coefficients, T* out) {
    for (int l = 0; l < m; ++l) {
      const T* c = coefficients + static_cast<size_t>(l) * terms;
      T w = c[0];
      for (int i = 0; i < n; ++i) w += c[1 + i] * xc[i];
      out[l] = w;
    }
  };
  values(p.upper_rules, ws->rule_value_upper_.data());
  if (!tied) values(p.lower_rules, ws->rule_value_lower_.data());
  FlsParameters<T> q = p;
  q.upper_rules = ws->rule_value_upper_.data();
  q.lower_rules = tied ? q.upper_rules : ws->rule_value_lower_.data();
  FlsRegressor<T>* inner = regressor != nullptr ? &ws->rule_regressor_ : nullptr;
  const T y = EvaluateKernel<T, 0, Math>(layout, q, x, ws, inner);
  if (regressor != nullptr) {
    auto spread = [&](const std::vector<T>& xi, std::vector<T>* out) {
      for (int l = 0; l < m; ++l) {
        T* o = out->data() + static_cast<size_t>(l) * terms;
        o[0] = xi[static_cast<size_t>(l)];
        for (int i = 0; i < n; ++i) o[1 + i] = xi[static_cast<size_t>(l)] * xc[i];
      }
    };
    spread(inner->upper, &regressor->upper);
    spread(inner->lower, &regressor->lower);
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
  if (layout.FirstOrder()) return fls_internal::EvaluateFirstOrder<T, StdBatchMath>(layout, p, x, ws, regressor);
  return fls_internal::EvaluateKernel<T, 0, StdBatchMath>(layout, p, x, ws, regressor);
}

// The double overload (chosen over the template for double arguments): the same kernel, compiled in
// fls_evaluator.cpp per backend (evaluator_backend.hpp), with poly_math's log / exp / pow: the same bits on each.
double EvaluateFls(const FlsLayout& layout, const FlsParameters<double>& p, const double* x,
                   FlsWorkspace<double>* ws, FlsRegressor<double>* regressor = nullptr);

namespace fls_internal {
// The double overload without its special case (on AVX-512, T1 / T2 on two inputs of at most 8 MFs each take
// the dense kernel of src/fuzzy/avx512_dense_two_input.hpp): the same result by the general kernel, for tests
// and benchmarks to compare against.
double EvaluateFlsGeneralKernel(const FlsLayout& layout, const FlsParameters<double>& p, const double* x,
                                FlsWorkspace<double>* ws, FlsRegressor<double>* regressor = nullptr);
// Whether EvaluateFls takes that dense kernel for this layout on this CPU.
bool UsesDenseTwoInputKernel(const FlsLayout& layout);
// Stage 1's register compaction for two inputs (Avx512BatchMath::CompactTwoInputs), for tests; false (and
// nothing written) where the CPU has no AVX-512.
bool CompactTwoInputsForTest(const double* x, const double* c, const double* w, const int* mfs, double* diff,
                             double* width, int* index, int* count);
}  // namespace fls_internal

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
