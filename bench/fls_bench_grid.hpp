// The evaluator benchmarks' grid (issue 2): centres evenly spaced on [-2, 2] (spacing 1), 5 MFs per input,
// wu = 1.5, wl = 1.0 (T1: wl = wu = 1.5), default slices, consequents uniform in [-1, 1] (seed 42), and
// kNumPoints points uniform in [-2, 2]^n (seed 7). Shared by fls_bench and fls_latency_bench.
#pragma once

#include <array>
#include <random>
#include <string>
#include <vector>

#include "t3tune/fuzzy/fls_model.hpp"

namespace t3tune::bench {

constexpr int kNumPoints = 4096;

inline FlsModel BenchModel(FlsType type, int num_inputs) {
  std::vector<std::string> names;
  for (int i = 0; i < num_inputs; ++i) names.push_back("x" + std::to_string(i + 1));
  FlsModel m = FlsModel::MakeGrid(type, names, std::vector<std::array<double, 2>>(num_inputs, {-2.0, 2.0}),
                                  std::vector<int>(num_inputs, 5), 1.5, 1.0);
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> w(-1.0, 1.0);
  for (size_t l = 0; l < m.upper_rules.size(); ++l) {
    m.upper_rules[l] = w(rng);
    m.lower_rules[l] = type == FlsType::kT1 ? m.upper_rules[l] : w(rng);
  }
  return m;
}

inline std::vector<double> BenchPoints(int num_inputs) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  std::vector<double> x(static_cast<size_t>(kNumPoints * num_inputs));
  for (double& v : x) v = u(rng);
  return x;
}

}  // namespace t3tune::bench
