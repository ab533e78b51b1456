// Evaluation of a T1/T2/T3 FLS (SPEC section 2), written once for any scalar so that ceres::Jet
// flows through it (identification) and plain doubles run fast (rollouts, eval).
//
//   FlsLayout layout(model);
//   FlsWorkspace<double> ws(layout);                     // reusable; no allocation per evaluation
//   FlsParameters<double> p = FlsParameters<double>::Of(model);
//   FlsRegressor<double> reg(layout);                    // optional
//   double y = EvaluateFls(layout, p, x, &ws, &reg);     // x: one value per input
//
// Only MFs whose support contains the (clamped) input are visited, and only the rules they span.
// y is linear in the consequents: y = reg.upper . wbar + reg.lower . wlow.
// A zero denominator at a level makes that level's contribution 0 and is counted in ws.zero_denominators.
//
// Parameter arrays are flat: centres/upper_widths/lower_widths have layout.NumMfsTotal() entries
// (input i's MFs start at layout.mf_offset[i]); the rule vectors have layout.num_rules entries.
// For T1, pass the same arrays for upper and lower widths and for upper and lower rules.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "t3tune/fuzzy/fls_layout.hpp"
#include "t3tune/fuzzy/fls_model.hpp"
#include "t3tune/fuzzy/membership.hpp"

namespace t3tune {

template <typename T>
struct FlsParameters {
  const T* centres = nullptr;
  const T* upper_widths = nullptr;
  const T* lower_widths = nullptr;
  const T* upper_rules = nullptr;
  const T* lower_rules = nullptr;
};

// Views of a model's own double arrays (flattened copies are kept in FlsFlatParameters).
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
class FlsWorkspace {
 public:
  explicit FlsWorkspace(const FlsLayout& layout)
      : num_levels_(layout.NumLevels()),
        max_mfs_(layout.MaxMfsPerInput()),
        active_count_(layout.NumInputs()),
        active_lower_count_(layout.NumInputs()),
        active_index_(static_cast<size_t>(layout.NumInputs() * max_mfs_)),
        upper_value_(static_cast<size_t>(layout.NumInputs() * max_mfs_ * num_levels_)),
        lower_value_(static_cast<size_t>(layout.NumInputs() * max_mfs_ * num_levels_)),
        prefix_upper_(static_cast<size_t>((layout.NumInputs() + 1) * num_levels_)),
        prefix_lower_(static_cast<size_t>((layout.NumInputs() + 1) * num_levels_)),
        numerator_(static_cast<size_t>(num_levels_)),
        denominator_(static_cast<size_t>(num_levels_)),
        odometer_(static_cast<size_t>(layout.NumInputs())),
        active_rule_(static_cast<size_t>(layout.num_rules)),
        active_rule_upper_(static_cast<size_t>(layout.num_rules * num_levels_)),
        active_rule_lower_(static_cast<size_t>(layout.num_rules * num_levels_)) {}

  std::int64_t zero_denominators = 0;  // events since construction (or the caller's last reset)
  std::int64_t evaluations = 0;

 private:
  template <typename S>
  friend S EvaluateFls(const FlsLayout&, const FlsParameters<S>&, const S*, FlsWorkspace<S>*, FlsRegressor<S>*);

  int num_levels_, max_mfs_;
  std::vector<int> active_count_, active_lower_count_, active_index_;
  std::vector<T> upper_value_, lower_value_;  // [input][active slot][level]
  std::vector<T> prefix_upper_, prefix_lower_;
  std::vector<T> numerator_, denominator_;
  std::vector<int> odometer_;
  std::vector<int> active_rule_;
  std::vector<T> active_rule_upper_, active_rule_lower_;  // [active rule][level]
};

template <typename T>
T EvaluateFls(const FlsLayout& layout, const FlsParameters<T>& p, const T* x, FlsWorkspace<T>* ws,
              FlsRegressor<T>* regressor = nullptr) {
  const int n = layout.NumInputs();
  const int nq = ws->num_levels_;
  const int stride_mf = ws->max_mfs_;
  ++ws->evaluations;

  // 1. Active MFs of each input, their memberships at every level.
  for (int i = 0; i < n; ++i) {
    const int off = layout.mf_offset[i];
    const int count = layout.mfs[i];
    T lo = p.centres[off], hi = p.centres[off];
    for (int j = 1; j < count; ++j) {
      if (p.centres[off + j] < lo) lo = p.centres[off + j];
      if (p.centres[off + j] > hi) hi = p.centres[off + j];
    }
    T xi = x[i];
    if (xi < lo) xi = lo;
    if (xi > hi) xi = hi;
    int active = 0, active_lower = 0;
    int* index = &ws->active_index_[static_cast<size_t>(i * stride_mf)];
    // Upper support contains lower support (wl <= wu), so lower-active MFs are listed first.
    for (int pass = 0; pass < 2; ++pass) {
      for (int j = 0; j < count; ++j) {
        const T& c = p.centres[off + j];
        T diff = xi - c;
        if (diff < T(0.0)) diff = -diff;
        const bool in_lower = diff < p.lower_widths[off + j];
        const bool in_upper = diff < p.upper_widths[off + j];
        if (pass == 0 ? !in_lower : (in_lower || !in_upper)) continue;
        T* up = &ws->upper_value_[static_cast<size_t>((i * stride_mf + active) * nq)];
        T* lw = &ws->lower_value_[static_cast<size_t>((i * stride_mf + active) * nq)];
        const T du = NormalisedDistance(xi, c, p.upper_widths[off + j]);
        for (int q = 0; q < nq; ++q) up[q] = T(1.0) - UnitPower(du, 1.0 / layout.levels[q]);
        if (in_lower) {
          const T dl = NormalisedDistance(xi, c, p.lower_widths[off + j]);
          for (int q = 0; q < nq; ++q) lw[q] = T(1.0) - UnitPower(dl, layout.levels[q]);
          ++active_lower;
        } else {
          for (int q = 0; q < nq; ++q) lw[q] = T(0.0);
        }
        index[active++] = j;
      }
    }
    ws->active_count_[i] = active;
    ws->active_lower_count_[i] = active_lower;
  }

  for (int q = 0; q < nq; ++q) {
    ws->numerator_[q] = T(0.0);
    ws->denominator_[q] = T(0.0);
  }
  int num_active_rules = 0;
  bool any_empty = false;
  for (int i = 0; i < n; ++i) any_empty = any_empty || ws->active_count_[i] == 0;

  // 2. Rules spanned by the active MFs (odometer over inputs, last fastest), prefix products per level.
  if (!any_empty && n > 0) {
    for (int q = 0; q < nq; ++q) {
      ws->prefix_upper_[q] = T(1.0);
      ws->prefix_lower_[q] = T(1.0);
    }
    std::fill(ws->odometer_.begin(), ws->odometer_.end(), 0);
    int depth = 0;
    while (true) {
      // Extend prefix products from `depth` to the last input.
      for (int i = depth; i < n; ++i) {
        const int slot = ws->odometer_[i];
        const T* up = &ws->upper_value_[static_cast<size_t>((i * stride_mf + slot) * nq)];
        const T* lw = &ws->lower_value_[static_cast<size_t>((i * stride_mf + slot) * nq)];
        const T* pu = &ws->prefix_upper_[static_cast<size_t>(i * nq)];
        const T* pl = &ws->prefix_lower_[static_cast<size_t>(i * nq)];
        T* nu = &ws->prefix_upper_[static_cast<size_t>((i + 1) * nq)];
        T* nl = &ws->prefix_lower_[static_cast<size_t>((i + 1) * nq)];
        for (int q = 0; q < nq; ++q) {
          nu[q] = pu[q] * up[q];
          nl[q] = pl[q] * lw[q];
        }
      }
      int rule = 0;
      for (int i = 0; i < n; ++i) {
        rule += ws->active_index_[static_cast<size_t>(i * stride_mf + ws->odometer_[i])] * layout.rule_stride[i];
      }
      const T* fu = &ws->prefix_upper_[static_cast<size_t>(n * nq)];
      const T* fl = &ws->prefix_lower_[static_cast<size_t>(n * nq)];
      const T& wbar = p.upper_rules[rule];
      const T& wlow = p.lower_rules[rule];
      T* ru = &ws->active_rule_upper_[static_cast<size_t>(num_active_rules * nq)];
      T* rl = &ws->active_rule_lower_[static_cast<size_t>(num_active_rules * nq)];
      for (int q = 0; q < nq; ++q) {
        ws->numerator_[q] += fu[q] * wbar + fl[q] * wlow;
        ws->denominator_[q] += fu[q] + fl[q];
        ru[q] = fu[q];
        rl[q] = fl[q];
      }
      ws->active_rule_[static_cast<size_t>(num_active_rules++)] = rule;
      // Advance the odometer.
      int i = n - 1;
      while (i >= 0 && ++ws->odometer_[i] == ws->active_count_[i]) {
        ws->odometer_[i] = 0;
        --i;
      }
      if (i < 0) break;
      depth = i;
    }
  }

  // 3. Type reduction: y = sum_q weight_q * N_q / D_q.
  T y = T(0.0);
  for (int q = 0; q < nq; ++q) {
    if (ws->denominator_[q] == T(0.0)) {
      ++ws->zero_denominators;
      ws->denominator_[q] = T(0.0);
      continue;
    }
    y += layout.level_weight[q] * ws->numerator_[q] / ws->denominator_[q];
  }

  if (regressor != nullptr) {
    std::fill(regressor->upper.begin(), regressor->upper.end(), T(0.0));
    std::fill(regressor->lower.begin(), regressor->lower.end(), T(0.0));
    for (int r = 0; r < num_active_rules; ++r) {
      const int rule = ws->active_rule_[static_cast<size_t>(r)];
      const T* ru = &ws->active_rule_upper_[static_cast<size_t>(r * nq)];
      const T* rl = &ws->active_rule_lower_[static_cast<size_t>(r * nq)];
      T xu = T(0.0), xl = T(0.0);
      for (int q = 0; q < nq; ++q) {
        if (ws->denominator_[q] == T(0.0)) continue;
        const T g = layout.level_weight[q] / ws->denominator_[q];
        xu += g * ru[q];
        xl += g * rl[q];
      }
      regressor->upper[static_cast<size_t>(rule)] = xu;
      regressor->lower[static_cast<size_t>(rule)] = xl;
    }
  }
  return y;
}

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
