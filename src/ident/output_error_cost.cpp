#include "t3tune/ident/output_error_cost.hpp"

#include <algorithm>
#include <utility>

#include "fls_jet_parameters.hpp"
#include "t3tune/sim/rk4.hpp"

namespace t3tune {

using internal::StrideJet;

struct OutputErrorCost::Scratch {
  explicit Scratch(const FlsParameterVector& pv)
      : arrays(pv), ws(pv.layout()), jets(pv), jet_ws(pv.layout()),
        mf_mask(static_cast<size_t>(pv.NumMfs())), rule_mask(static_cast<size_t>(pv.NumRules())) {}
  FlsArrays<double> arrays;
  FlsWorkspace<double> ws;
  internal::FlsJetParameters jets;
  FlsWorkspace<StrideJet> jet_ws;
  internal::ActiveMfs active;
  std::vector<char> mf_mask, rule_mask;
  std::vector<int> ids;
  std::vector<double> z3;
  std::vector<StrideJet> z3_jet;
};

namespace {

// Integrates the window; on_eval(x) is called with every FLS input vector (double pass only).
template <typename T, typename OnEval>
void Simulate(const OutputErrorWindow& w, const FlsLayout& layout, const FlsParameters<T>& p, FlsWorkspace<T>* ws,
              const T& z3_start, T* out, OnEval&& on_eval) {
  const int n = layout.NumInputs();
  T x[16];
  std::vector<T> xv;
  T* xp = x;
  if (n > 16) {
    xv.resize(static_cast<size_t>(n));
    xp = xv.data();
  }
  T z = z3_start;
  out[0] = z;
  for (int k = 0; k + 1 < w.count; ++k) {
    const double t0 = w.t[k], dt = w.t[k + 1] - w.t[k];
    auto lerp = [&](const double* c, double theta) { return c[k] + theta * (c[k + 1] - c[k]); };
    auto rhs = [&](double tau, const T* state, T* dz) {
      const double theta = (tau - t0) / dt;
      for (int i = 0; i < n; ++i) {
        if (w.input_is_time[static_cast<size_t>(i)]) {
          xp[i] = T(tau);
        } else if (w.inputs[static_cast<size_t>(i)] == nullptr) {
          xp[i] = state[0];
        } else {
          xp[i] = T(lerp(w.inputs[static_cast<size_t>(i)], theta));
        }
      }
      on_eval(xp);
      dz[0] = EvaluateFls(layout, p, xp, ws) + lerp(w.z2, theta) * lerp(w.u1, theta);
    };
    const double h = dt / w.substeps;
    for (int s = 0; s < w.substeps; ++s) Rk4Step<1>(rhs, t0 + s * h, h, &z);
    out[k + 1] = z;
  }
}

}  // namespace

OutputErrorCost::OutputErrorCost(const FlsParameterVector* pv, OutputErrorWindow window,
                                 const ceres::LossFunction* loss)
    : pv_(pv), w_(std::move(window)), loss_(loss), scratch_(std::make_unique<Scratch>(*pv)) {
  set_num_residuals(w_.count);
  mutable_parameter_block_sizes()->push_back(pv->ShapeSize());
  mutable_parameter_block_sizes()->push_back(pv->ConsequentSize());
  mutable_parameter_block_sizes()->push_back(1);
  scratch_->z3.resize(static_cast<size_t>(w_.count));
  scratch_->z3_jet.resize(static_cast<size_t>(w_.count));
}

OutputErrorCost::~OutputErrorCost() = default;

void OutputErrorCost::Predict(const double* shape, const double* consequents, double z3_start, double* z3_out) const {
  Scratch& s = *scratch_;
  pv_->Map(shape, consequents, &s.arrays);
  Simulate(w_, pv_->layout(), s.arrays.View(), &s.ws, z3_start, z3_out, [](const double*) {});
}

bool OutputErrorCost::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  Scratch& s = *scratch_;
  const FlsLayout& layout = pv_->layout();
  const int ns = pv_->ShapeSize(), nc = pv_->ConsequentSize();
  const bool want = jacobians != nullptr && (jacobians[0] != nullptr || jacobians[1] != nullptr || jacobians[2] != nullptr);
  pv_->Map(parameters[0], parameters[1], &s.arrays);
  const FlsParameters<double> p = s.arrays.View();
  if (want) {
    std::fill(s.mf_mask.begin(), s.mf_mask.end(), 0);
    std::fill(s.rule_mask.begin(), s.rule_mask.end(), 0);
  }
  Simulate(w_, layout, p, &s.ws, parameters[2][0], s.z3.data(), [&](const double* x) {
    if (!want) return;
    internal::FindActiveMfs(layout, p, x, &s.active);
    for (int mf : s.active.mfs) s.mf_mask[static_cast<size_t>(mf)] = 1;
    internal::ForEachActiveRule(layout, s.active, [&](int rule) { s.rule_mask[static_cast<size_t>(rule)] = 1; });
  });
  double factor[256];
  std::vector<double> factor_heap;
  double* f = factor;
  if (w_.count > 256) {
    factor_heap.resize(static_cast<size_t>(w_.count));
    f = factor_heap.data();
  }
  for (int k = 0; k < w_.count; ++k) {
    double r = (s.z3[static_cast<size_t>(k)] - w_.z3[k]) * w_.scale;
    f[k] = internal::ApplyRobustLoss(loss_, &r) * w_.scale;
    residuals[k] = r;
  }
  if (!want) return true;
  for (int b = 0; b < 3; ++b) {
    if (jacobians[b] != nullptr) {
      const int size = b == 0 ? ns : b == 1 ? nc : 1;
      std::fill(jacobians[b], jacobians[b] + static_cast<size_t>(w_.count) * size, 0.0);
    }
  }
  std::vector<int>& mfs = s.active.mfs;  // reused as the list of MFs the window touches
  mfs.clear();
  for (int mf = 0; mf < pv_->NumMfs(); ++mf) {
    if (s.mf_mask[static_cast<size_t>(mf)]) mfs.push_back(mf);
  }
  internal::ShapeIds(*pv_, mfs, &s.ids);
  for (int rule = 0; rule < pv_->NumRules(); ++rule) {
    if (!s.rule_mask[static_cast<size_t>(rule)]) continue;
    for (int t = 0; t < pv_->RuleTerms(); ++t) {
      s.ids.push_back(ns + pv_->UpperTermIndex(rule, t));
      if (!pv_->Tied()) s.ids.push_back(ns + pv_->LowerTermIndex(rule, t));
    }
  }
  const int state_id = pv_->NumParameters();
  s.ids.push_back(state_id);
  s.jets.SetValues(parameters[0], parameters[1]);
  for (size_t begin = 0; begin < s.ids.size(); begin += internal::kJetStride) {
    const int count = static_cast<int>(std::min<size_t>(internal::kJetStride, s.ids.size() - begin));
    const int* ids = &s.ids[begin];
    s.jets.Seed(ids, count);
    StrideJet z0(parameters[2][0]);
    for (int k = 0; k < count; ++k) {
      if (ids[k] == state_id) z0.v[k] = 1.0;
    }
    Simulate(w_, layout, s.jets.View(), &s.jet_ws, z0, s.z3_jet.data(), [](const StrideJet*) {});
    for (int r = 0; r < w_.count; ++r) {
      const StrideJet& z = s.z3_jet[static_cast<size_t>(r)];
      for (int k = 0; k < count; ++k) {
        const int id = ids[k];
        const double d = f[r] * z.v[k];
        if (id < ns) {
          if (jacobians[0] != nullptr) jacobians[0][static_cast<size_t>(r) * ns + id] = d;
        } else if (id < state_id) {
          if (jacobians[1] != nullptr) jacobians[1][static_cast<size_t>(r) * nc + (id - ns)] = d;
        } else if (jacobians[2] != nullptr) {
          jacobians[2][r] = d;
        }
      }
    }
  }
  return true;
}

}  // namespace t3tune
