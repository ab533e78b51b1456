#include "t3tune/ident/fls_regularisation.hpp"

#include <cmath>

#include "t3tune/core/atomic_file.hpp"

namespace t3tune {

bool FlsRegularisation::IsValid(std::string* why) const {
  const std::pair<const char*, double> items[5] = {{"smoothing", smoothing}, {"interaction", interaction}, {"tie", tie}, {"ridge", ridge}, {"shape", shape}};
  for (const auto& [name, v] : items) {
    if (!std::isfinite(v) || v < 0.0) {
      if (why != nullptr) *why = std::string("FlsRegularisation::") + name + " = " + FormatDouble(v) + "; must be >= 0";
      return false;
    }
  }
  return true;
}

LinearPrior ConsequentPrior(const FlsParameterVector& pv, const FlsRegularisation& reg, int num_samples) {
  const FlsLayout& layout = pv.layout();
  const int m = pv.NumRules(), terms = pv.RuleTerms(), per_side = pv.ConsequentsPerSide();
  LinearPrior prior(pv.ConsequentSize());
  // Rule neighbours are penalised term by term (for first-order consequents each slope like the constant).
  auto at = [&](int side, int rule, int term) { return side * per_side + rule * terms + term; };
  const double n = static_cast<double>(num_samples);
  const int vectors = pv.Tied() ? 1 : 2;
  if (reg.smoothing > 0.0) {
    const double w = std::sqrt(reg.smoothing * n);
    for (int v = 0; v < vectors; ++v) {
      for (int l = 0; l < m; ++l) {
        for (int i = 0; i < layout.NumInputs(); ++i) {
          const int stride = layout.rule_stride[static_cast<size_t>(i)];
          const int j = (l / stride) % layout.mfs[static_cast<size_t>(i)];
          if (j == 0 || j + 1 == layout.mfs[static_cast<size_t>(i)]) continue;
          for (int t = 0; t < terms; ++t) {
            prior.AddRow({{at(v, l - stride, t), 1.0}, {at(v, l, t), -2.0}, {at(v, l + stride, t), 1.0}}, w);
          }
        }
      }
    }
  }
  if (reg.interaction > 0.0) {
    const double w = std::sqrt(reg.interaction * n);
    const int ni = layout.NumInputs();
    for (int v = 0; v < vectors; ++v) {
      for (int l = 0; l < m; ++l) {
        for (int a = 0; a < ni; ++a) {
          const int sa = layout.rule_stride[static_cast<size_t>(a)];
          if ((l / sa) % layout.mfs[static_cast<size_t>(a)] + 1 == layout.mfs[static_cast<size_t>(a)]) continue;
          for (int b = a + 1; b < ni; ++b) {
            const int sb = layout.rule_stride[static_cast<size_t>(b)];
            if ((l / sb) % layout.mfs[static_cast<size_t>(b)] + 1 == layout.mfs[static_cast<size_t>(b)]) continue;
            for (int t = 0; t < terms; ++t) {
              prior.AddRow({{at(v, l, t), 1.0}, {at(v, l + sa, t), -1.0}, {at(v, l + sb, t), -1.0},
                            {at(v, l + sa + sb, t), 1.0}},
                           w);
            }
          }
        }
      }
    }
  }
  if (!pv.Tied() && reg.tie > 0.0) {
    const double w = std::sqrt(reg.tie * n);
    for (int k = 0; k < per_side; ++k) prior.AddRow({{k, 1.0}, {per_side + k, -1.0}}, w);
  }
  if (reg.ridge > 0.0) {
    const double w = std::sqrt(reg.ridge * n);
    for (int k = 0; k < pv.ConsequentSize(); ++k) prior.AddRow({{k, 1.0}}, w);
  }
  return prior;
}

LinearPrior ShapePrior(const FlsParameterVector& pv, const double* initial_shape, const std::vector<double>& spacing,
                       const FlsRegularisation& reg, int num_samples) {
  LinearPrior prior(pv.ShapeSize());
  prior.origin.assign(initial_shape, initial_shape + pv.ShapeSize());
  if (reg.shape <= 0.0) return prior;
  const double w = std::sqrt(reg.shape * static_cast<double>(num_samples));
  for (int mf = 0; mf < pv.NumMfs(); ++mf) {
    prior.AddRow({{pv.CentreIndex(mf), 1.0 / spacing[static_cast<size_t>(mf)]}}, w);
    prior.AddRow({{pv.LogWidthIndex(mf), 1.0}}, w);
    if (!pv.Tied()) prior.AddRow({{pv.RatioIndex(mf), 1.0}}, w);
  }
  return prior;
}

}  // namespace t3tune
