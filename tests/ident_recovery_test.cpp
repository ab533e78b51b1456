// Recovery: noise-free data from a known T3 model whose MF widths are NOT those of the initial grid (the
// centres are on the grid: the T3 lower membership 1 - d^0.2 has an infinite slope at its centre, which makes
// centre positions a poor target for a derivative-based fit); the fit (grid start, least-squares consequents,
// Levenberg-Marquardt over the MF shapes) must reproduce it on the validation blocks.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "t3tune/fuzzy/fls_evaluator.hpp"
#include "t3tune/ident/gaussian_sampler.hpp"
#include "t3tune/ident/identify.hpp"

namespace t3tune {
namespace {

FlsModel TruthModel() {
  FlsModel m = FlsModel::MakeGrid(FlsType::kT3, {"a", "b"}, {{-1.0, 1.0}, {-1.0, 1.0}}, {4, 4});
  // Grid spacing 2/3; the fit starts at wu = 1.5 * spacing = 1, wl = spacing = 0.667.
  m.inputs[0].upper_widths = {0.8, 1.1, 0.9, 1.2};
  m.inputs[0].lower_widths = {0.5, 0.8, 0.6, 0.7};
  m.inputs[1].upper_widths = {1.15, 0.85, 1.0, 0.9};
  m.inputs[1].lower_widths = {0.75, 0.55, 0.8, 0.6};
  for (int l = 0; l < m.NumRules(); ++l) {
    const double a = m.inputs[0].centres[static_cast<size_t>(l / 4)], b = m.inputs[1].centres[static_cast<size_t>(l % 4)];
    m.upper_rules[static_cast<size_t>(l)] = std::sin(2.0 * a) + b * b + 0.1;
    m.lower_rules[static_cast<size_t>(l)] = std::sin(2.0 * a) + b * b - 0.1 * a;
  }
  return m;
}

TEST(IdentRecovery, KnownT3ModelIsReproduced) {
  const FlsModel truth = TruthModel();
  std::string why;
  ASSERT_TRUE(truth.IsValid(&why)) << why;
  FlsEvaluator eval(truth);
  GaussianSampler rng(77);
  IdentData d;
  d.source = "recovery";
  d.input_names = {"a", "b"};
  const int n = 3000;
  for (int k = 0; k < n; ++k) {
    // The first two samples pin the data range to the centres' range [-1, 1] (the grid start spans it).
    const double x[2] = {k == 0 ? -1.0 : k == 1 ? 1.0 : rng.Uniform(-1.0, 1.0), k == 0 ? -1.0 : k == 1 ? 1.0 : rng.Uniform(-1.0, 1.0)};
    d.x.insert(d.x.end(), x, x + 2);
    d.y.push_back(eval.Evaluate(x));
    d.t.push_back(0.005 * k);  // 15 s: validation = every 5th block of 0.5 s
    d.validation.push_back((static_cast<int>(d.t.back() / 0.5) % 5) == 4);
  }
  d.z3 = d.z3_smooth = d.z2 = d.u1 = std::vector<double>(static_cast<size_t>(n), 0.0);
  d.Finalise();

  IdentifyOptions o;
  o.type = FlsType::kT3;
  o.inputs = {"a", "b"};
  o.mfs = {4};
  o.num_threads = 2;
  o.max_iterations = 200;
  IdentifySummary s;
  const FlsModel fit = FitIdentData(d, o, &s);
  std::printf("%s\n", s.BriefReport().c_str());
  EXPECT_EQ(s.num_validation, 600);
  // Nested: T1 and T2 first (they cannot represent the T3 truth), then T3; the chain's grid start is far off.
  ASSERT_EQ(s.stages.size(), 3u);
  EXPECT_GT(s.stages.front().initial_validation_rmse, 1e-2) << "the start must differ from the truth";
  EXPECT_GT(s.stages[1].fitted_validation_rmse, 1e-3) << "a T2 cannot reproduce the T3 truth";
  EXPECT_LE(s.validation_rmse, 1e-3) << s.BriefReport();
  EXPECT_LE(s.train_rmse, 1e-3);
  // The fitted model file reproduces the truth off the samples too (a grid over the domain).
  FlsEvaluator fitted(fit);
  double worst = 0.0;
  for (int i = 0; i <= 40; ++i) {
    for (int j = 0; j <= 40; ++j) {
      const double x[2] = {-1.0 + 0.05 * i, -1.0 + 0.05 * j};
      worst = std::max(worst, std::abs(fitted.Evaluate(x) - eval.Evaluate(x)));
    }
  }
  EXPECT_LE(worst, 1e-2);
}

}  // namespace
}  // namespace t3tune
