#include "t3tune/fuzzy/fls_layout.hpp"

#include <algorithm>

namespace t3tune {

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

  double total = 0.0;
  for (const FlsSlice& s : model.slices) {
    for (double a : {s.lower_level, s.upper_level}) {
      total += a;
      auto it = std::find(levels.begin(), levels.end(), a);
      if (it == levels.end()) {
        levels.push_back(a);
        level_weight.push_back(a);
      } else {
        level_weight[static_cast<size_t>(it - levels.begin())] += a;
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
