// Private to src/ident: forward-mode derivatives of an FLS output with respect to a FEW raw parameters at
// a time. A sample touches only the MFs whose support contains it and the rules they span, so instead of a
// Jet over all parameters the costs seed at most kJetStride of the touched ones per pass (ceres::Jet flows
// through the parameterisation wu = exp(s), wl = wu * sigmoid(r) and through EvaluateFls unchanged).
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include <ceres/jet.h>
#include <ceres/loss_function.h>

#include "t3tune/fuzzy/fls_evaluator.hpp"
#include "t3tune/ident/fls_parameter_vector.hpp"

namespace t3tune::internal {

constexpr int kJetStride = 16;
using StrideJet = ceres::Jet<double, kJetStride>;

// Raw parameter ids: [0, ShapeSize) the shape block, then ShapeSize + k for consequent k.
template <int N>
class FlsJetParametersN {
 public:
  using Jet = ceres::Jet<double, N>;
  explicit FlsJetParametersN(const FlsParameterVector& pv)
      : pv_(pv), shape_(static_cast<size_t>(pv.ShapeSize())), arrays_(pv),
        consequents_(static_cast<size_t>(pv.ConsequentSize())), slot_(static_cast<size_t>(pv.ShapeSize()), -1) {}

  // Constant Jets at these raw values (clears any seeding).
  void SetValues(const double* shape, const double* consequents) {
    shape_.assign(shape, shape + pv_.ShapeSize());
    for (int k = 0; k < pv_.ConsequentSize(); ++k) consequents_[static_cast<size_t>(k)] = Jet(consequents[k]);
    for (int j = 0; j < pv_.NumMfs(); ++j) SetMf(j);
    constant_upper_.resize(static_cast<size_t>(pv_.NumMfs()));
    constant_lower_.resize(static_cast<size_t>(pv_.NumMfs()));
    for (int j = 0; j < pv_.NumMfs(); ++j) {
      constant_upper_[static_cast<size_t>(j)] = arrays_.upper_widths[static_cast<size_t>(j)].a;
      if (!pv_.Tied()) constant_lower_[static_cast<size_t>(j)] = arrays_.lower_widths[static_cast<size_t>(j)].a;
    }
    arrays_.upper_rules = consequents_.data();
    arrays_.lower_rules = consequents_.data() + (pv_.Tied() ? 0 : pv_.ConsequentsPerSide());
    touched_mfs_.clear();
    touched_consequents_.clear();
  }

  // Seeds ids[0..count) (count <= N) to derivative slots 0..count-1; ids >= NumParameters are
  // ignored (the caller seeds its own extra parameters). Undoes the previous seeding first.
  void Seed(const int* ids, int count) {
    for (int j : touched_mfs_) ResetMf(j);
    for (int k : touched_consequents_) consequents_[static_cast<size_t>(k)].v.setZero();
    touched_mfs_.clear();
    touched_consequents_.clear();
    const int nmf = pv_.NumMfs();
    for (int s = 0; s < count; ++s) {
      const int id = ids[s];
      if (id < pv_.ShapeSize()) {
        slot_[static_cast<size_t>(id)] = s;
        const int mf = id % nmf;
        bool seen = false;
        for (int j : touched_mfs_) seen = seen || j == mf;
        if (!seen) touched_mfs_.push_back(mf);
      } else if (id < pv_.NumParameters()) {
        const int k = id - pv_.ShapeSize();
        consequents_[static_cast<size_t>(k)].v[s] = 1.0;
        touched_consequents_.push_back(k);
      }
    }
    for (int j : touched_mfs_) SetMf(j);
    for (int s = 0; s < count; ++s) {
      if (ids[s] < pv_.ShapeSize()) slot_[static_cast<size_t>(ids[s])] = -1;
    }
  }

  FlsParameters<Jet> View() const { return arrays_.View(); }

 private:
  Jet Raw(int index) const {
    Jet v(shape_[static_cast<size_t>(index)]);
    const int s = slot_[static_cast<size_t>(index)];
    if (s >= 0) v.v[s] = 1.0;
    return v;
  }
  // Back to constants without recomputing the parameterisation.
  void ResetMf(int j) {
    const size_t u = static_cast<size_t>(j);
    arrays_.centres[u] = Jet(shape_[static_cast<size_t>(pv_.CentreIndex(j))]);
    arrays_.upper_widths[u] = Jet(constant_upper_[u]);
    if (!pv_.Tied()) arrays_.lower_widths[u] = Jet(constant_lower_[u]);
  }
  // MF j's centre and widths as Jets, through the parameterisation.
  void SetMf(int j) {
    using std::exp;
    const size_t u = static_cast<size_t>(j);
    arrays_.centres[u] = Raw(pv_.CentreIndex(j));
    arrays_.upper_widths[u] = exp(Raw(pv_.LogWidthIndex(j)));
    if (!pv_.Tied()) arrays_.lower_widths[u] = arrays_.upper_widths[u] / (1.0 + exp(-Raw(pv_.RatioIndex(j))));
  }

  const FlsParameterVector& pv_;
  std::vector<double> shape_;
  FlsArrays<Jet> arrays_;
  std::vector<Jet> consequents_;
  std::vector<double> constant_upper_, constant_lower_;  // the widths' values at SetValues
  std::vector<int> slot_;  // per shape index, its slot in the current pass (-1: not seeded)
  std::vector<int> touched_mfs_, touched_consequents_;
};

using FlsJetParameters = FlsJetParametersN<kJetStride>;

// MFs the evaluator visits at x (upper support contains the clamped input), per input, global indices.
struct ActiveMfs {
  std::vector<int> begin;  // input i's MFs are mfs[begin[i] .. begin[i + 1])
  std::vector<int> mfs;
};

inline void FindActiveMfs(const FlsLayout& layout, const FlsParameters<double>& p, const double* x, ActiveMfs* out) {
  const int n = layout.NumInputs();
  out->begin.resize(static_cast<size_t>(n + 1));
  out->mfs.clear();
  for (int i = 0; i < n; ++i) {
    out->begin[static_cast<size_t>(i)] = static_cast<int>(out->mfs.size());
    const int off = layout.mf_offset[static_cast<size_t>(i)], count = layout.mfs[static_cast<size_t>(i)];
    double lo = p.centres[off], hi = p.centres[off];
    for (int j = 1; j < count; ++j) {
      lo = std::min(lo, p.centres[off + j]);
      hi = std::max(hi, p.centres[off + j]);
    }
    const double xi = std::min(std::max(x[i], lo), hi);
    for (int j = 0; j < count; ++j) {
      if (std::abs(xi - p.centres[off + j]) < p.upper_widths[off + j]) out->mfs.push_back(off + j);
    }
  }
  out->begin[static_cast<size_t>(n)] = static_cast<int>(out->mfs.size());
}

// Calls f(rule) for every rule spanned by the active MFs (the rules with a nonzero firing).
template <typename F>
void ForEachActiveRule(const FlsLayout& layout, const ActiveMfs& a, F&& f) {
  const int n = layout.NumInputs();
  for (int i = 0; i < n; ++i) {
    if (a.begin[static_cast<size_t>(i)] == a.begin[static_cast<size_t>(i + 1)]) return;
  }
  std::vector<int> odo(static_cast<size_t>(n), 0);
  while (true) {
    int rule = 0;
    for (int i = 0; i < n; ++i) {
      const int mf = a.mfs[static_cast<size_t>(a.begin[static_cast<size_t>(i)] + odo[static_cast<size_t>(i)])];
      rule += (mf - layout.mf_offset[static_cast<size_t>(i)]) * layout.rule_stride[static_cast<size_t>(i)];
    }
    f(rule);
    int i = n - 1;
    while (i >= 0 && ++odo[static_cast<size_t>(i)] ==
                         a.begin[static_cast<size_t>(i + 1)] - a.begin[static_cast<size_t>(i)]) {
      odo[static_cast<size_t>(i)] = 0;
      --i;
    }
    if (i < 0) return;
  }
}

// The shape ids (centre, log width, ratio logit) of the given MFs.
inline void ShapeIds(const FlsParameterVector& pv, const std::vector<int>& mfs, std::vector<int>* ids) {
  ids->clear();
  for (int mf : mfs) {
    ids->push_back(pv.CentreIndex(mf));
    ids->push_back(pv.LogWidthIndex(mf));
    if (!pv.Tied()) ids->push_back(pv.RatioIndex(mf));
  }
}

// d FLS(x) / d shape at fixed consequents for the few shape ids a sample touches, in one Jet pass of the
// smallest stride (8, 16, 24 or 32) that holds them (several passes of 32 beyond that).
class ShapeGradient {
 public:
  explicit ShapeGradient(const FlsParameterVector& pv) : pv_(pv), k8_(pv), k16_(pv), k24_(pv), k32_(pv) {}

  void SetValues(const double* shape, const double* consequents) {
    shape_ = shape;
    consequents_ = consequents;
    k8_.fresh = k16_.fresh = k24_.fresh = k32_.fresh = false;
  }
  // row[ids[k]] = d y / d shape[ids[k]]; returns y.
  double Compute(const double* x, const std::vector<int>& ids, double* row) {
    const int count = static_cast<int>(ids.size());
    if (count <= 8) return Run(&k8_, x, ids, row);
    if (count <= 16) return Run(&k16_, x, ids, row);
    if (count <= 24) return Run(&k24_, x, ids, row);
    return Run(&k32_, x, ids, row);
  }

 private:
  template <int N>
  struct Kit {
    explicit Kit(const FlsParameterVector& pv)
        : jets(pv), ws(pv.layout()), x(static_cast<size_t>(pv.layout().NumInputs())) {}
    FlsJetParametersN<N> jets;
    FlsWorkspace<ceres::Jet<double, N>> ws;
    std::vector<ceres::Jet<double, N>> x;
    bool fresh = false;
  };
  template <int N>
  double Run(Kit<N>* kit, const double* x, const std::vector<int>& ids, double* row) {
    using J = ceres::Jet<double, N>;
    if (!kit->fresh) {
      kit->jets.SetValues(shape_, consequents_);
      kit->fresh = true;
    }
    for (size_t i = 0; i < kit->x.size(); ++i) kit->x[i] = J(x[i]);
    double y = 0.0;
    for (size_t b = 0; b < ids.size(); b += N) {
      const int count = static_cast<int>(std::min<size_t>(N, ids.size() - b));
      kit->jets.Seed(&ids[b], count);
      const J yj = EvaluateFls(pv_.layout(), kit->jets.View(), kit->x.data(), &kit->ws);
      for (int k = 0; k < count; ++k) row[ids[b + static_cast<size_t>(k)]] = yj.v[k];
      y = yj.a;
    }
    return y;
  }

  const FlsParameterVector& pv_;
  const double* shape_ = nullptr;
  const double* consequents_ = nullptr;
  Kit<8> k8_;
  Kit<16> k16_;
  Kit<24> k24_;
  Kit<32> k32_;
};

// Robust loss applied per residual inside a multi-residual block: r <- sign(r) sqrt(rho(r^2)), so the block's
// 1/2 |r|^2 is exactly 1/2 sum rho(r_i^2) (Ceres would apply a loss to the whole block's norm). Returns the
// factor d r_new / d r to scale that residual's Jacobian row with.
inline double ApplyRobustLoss(const ceres::LossFunction* loss, double* r) {
  if (loss == nullptr) return 1.0;
  const double s = (*r) * (*r);
  double rho[3];
  loss->Evaluate(s, rho);
  if (!(s > 0.0) || !(rho[0] > 0.0)) return std::sqrt(std::max(rho[1], 0.0));
  const double root = std::sqrt(rho[0]);
  const double factor = rho[1] * std::abs(*r) / root;
  *r = *r < 0.0 ? -root : root;
  return factor;
}

}  // namespace t3tune::internal
