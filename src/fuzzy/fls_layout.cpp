#include "t3tune/fuzzy/fls_layout.hpp"

#include <algorithm>

namespace t3tune {

namespace {

// The weights of one slice's two outputs under each reading of paper (23) (see OutputReading).
struct SliceWeights {
  OutputReading reading;
  double (*of_lower_level)(const FlsSlice&);  // weight of Fl_k, the output at al_k
  double (*of_upper_level)(const FlsSlice&);  // weight of Fu_k, the output at au_k
};
constexpr SliceWeights kSliceWeights[] = {
    {OutputReading::kOwnLevel, [](const FlsSlice& s) { return s.lower_level; },
     [](const FlsSlice& s) { return s.upper_level; }},
    {OutputReading::kInverseLevel, [](const FlsSlice& s) { return 1.0 / s.lower_level; },
     [](const FlsSlice& s) { return 1.0 / s.upper_level; }},
    {OutputReading::kCrossWeighted, [](const FlsSlice& s) { return s.upper_level; },
     [](const FlsSlice& s) { return s.lower_level; }},
};

const SliceWeights& WeightsOf(OutputReading reading) {
  for (const SliceWeights& w : kSliceWeights) {
    if (w.reading == reading) return w;
  }
  return kSliceWeights[0];
}

}  // namespace

FlsLayout::FlsLayout(const FlsModel& model) : type(model.type) {
  const int n = model.NumInputs();
  mfs.resize(static_cast<size_t>(n));
  mf_offset.assign(static_cast<size_t>(n + 1), 0);
  rule_stride.assign(static_cast<size_t>(n), 1);
  for (int i = 0; i < n; ++i) {
    mfs[i] = model.inputs[i].NumMfs();
    mf_offset[i + 1] = mf_offset[i] + mfs[i];
  }
  for (int i = n - 2; i >= 0; --i) rule_stride[i] = rule_stride[i + 1] * mfs[i + 1];
  num_rules = model.NumRules();
  consequent_terms = model.NumConsequentTerms();

  const SliceWeights& weights = WeightsOf(model.output_reading);
  double total = 0.0;
  for (const FlsSlice& s : model.slices) {
    const double pair[2][2] = {{s.lower_level, weights.of_lower_level(s)}, {s.upper_level, weights.of_upper_level(s)}};
    for (const auto& level_and_weight : pair) {
      const double a = level_and_weight[0], g = level_and_weight[1];
      total += g;
      auto it = std::find(levels.begin(), levels.end(), a);
      if (it == levels.end()) {
        levels.push_back(a);
        level_weight.push_back(g);
      } else {
        level_weight[static_cast<size_t>(it - levels.begin())] += g;
      }
    }
  }
  for (double& w : level_weight) w /= total;
  std::vector<double> inverse_levels;
  for (double a : levels) inverse_levels.push_back(1.0 / a);
  upper_powers = UnitPowerPlan(inverse_levels);
  lower_powers = UnitPowerPlan(levels);
}

int FlsLayout::MaxMfsPerInput() const {
  int m = 0;
  for (int v : mfs) m = std::max(m, v);
  return m;
}

}  // namespace t3tune
