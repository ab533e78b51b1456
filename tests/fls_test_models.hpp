// Shared by the evaluator tests: random models and points, and the pieces of the independent reference
// evaluation (every MF, every rule, nothing shared with the evaluator).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <string>
#include <vector>

#include "t3tune/fuzzy/fls_model.hpp"

namespace t3tune {
namespace fls_test {

inline double Clamp(double x, const std::vector<double>& c) {
  double lo = c[0], hi = c[0];
  for (double v : c) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  return std::min(std::max(x, lo), hi);
}

// MF indices of rule l, last input fastest.
inline std::vector<size_t> RuleIndices(const FlsModel& m, size_t l) {
  std::vector<size_t> j(m.inputs.size());
  for (size_t i = m.inputs.size(); i-- > 0;) {
    j[i] = l % m.inputs[i].centres.size();
    l /= m.inputs[i].centres.size();
  }
  return j;
}

// A model with irregular (unsorted) centres, random widths wl <= wu and random consequents (of `order`).
inline FlsModel RandomModel(FlsType type, const std::vector<int>& mfs, std::vector<FlsSlice> slices,
                            std::mt19937_64* rng, ConsequentOrder order = ConsequentOrder::kConstant) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  FlsModel m;
  m.type = type;
  m.slices = std::move(slices);
  m.consequent_order = order;
  for (size_t i = 0; i < mfs.size(); ++i) {
    FlsInput in;
    in.name = "x" + std::to_string(i);
    for (int j = 0; j < mfs[i]; ++j) {
      in.centres.push_back(-2.0 + 4.0 * (j + 0.3 * u(*rng)) / std::max(1, mfs[i] - 1));
      const double wu = 0.6 + 1.2 * u(*rng);
      in.upper_widths.push_back(wu);
      in.lower_widths.push_back(type == FlsType::kT1 ? wu : wu * (0.3 + 0.7 * u(*rng)));
    }
    if (mfs[i] > 2) std::swap(in.centres[0], in.centres[1]);  // centres need not be sorted
    m.inputs.push_back(in);
  }
  for (int k = 0; k < m.NumRuleParameters(); ++k) {
    m.upper_rules.push_back(-1.0 + 2.0 * u(*rng));
    m.lower_rules.push_back(type == FlsType::kT1 ? m.upper_rules.back() : -1.0 + 2.0 * u(*rng));
  }
  std::string why;
  EXPECT_TRUE(m.IsValid(&why)) << why;
  return m;
}

inline std::vector<std::vector<double>> RandomPoints(int n, int count, std::mt19937_64* rng) {
  std::uniform_real_distribution<double> u(-2.6, 2.6);  // includes points outside the centre range
  std::vector<std::vector<double>> pts(static_cast<size_t>(count), std::vector<double>(static_cast<size_t>(n)));
  for (auto& p : pts) {
    for (double& v : p) v = u(*rng);
  }
  return pts;
}

// sum_k reg_upper[k] c_upper[k] + reg_lower[k] c_lower[k]: the output the regressor claims (y is linear in the
// consequents).
template <typename Regressor>
double RegressorDot(const Regressor& reg, const FlsModel& m) {
  double dot = 0.0;
  for (size_t k = 0; k < m.upper_rules.size(); ++k) dot += reg.upper[k] * m.upper_rules[k] + reg.lower[k] * m.lower_rules[k];
  return dot;
}

}  // namespace fls_test
}  // namespace t3tune
