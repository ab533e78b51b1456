// The FLS evaluator (docs/definitions.md#the-fuzzy-system) against independent, plainly written references.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include <ceres/jet.h>

#include "t3tune/fuzzy/fls_evaluator.hpp"
#include "t3tune/fuzzy/fls_model.hpp"
#include "fls_test_models.hpp"

namespace t3tune {
namespace {

using namespace fls_test;

// --- Independent references (every MF, every rule, std::pow; nothing shared with the evaluator). ---

// Zero-order Takagi-Sugeno with triangular MFs (half-width wu), product t-norm, weighted average.
double TakagiSugeno(const FlsModel& m, const std::vector<double>& x) {
  double num = 0.0, den = 0.0;
  for (size_t l = 0; l < m.upper_rules.size(); ++l) {
    const std::vector<size_t> j = RuleIndices(m, l);
    double w = 1.0;
    for (size_t i = 0; i < m.inputs.size(); ++i) {
      const FlsInput& in = m.inputs[i];
      const double xi = Clamp(x[i], in.centres);
      w *= std::max(0.0, 1.0 - std::fabs(xi - in.centres[j[i]]) / in.upper_widths[j[i]]);
    }
    num += w * m.upper_rules[l];
    den += w;
  }
  return den == 0.0 ? 0.0 : num / den;
}

// docs/definitions.md#the-fuzzy-system verbatim: y = sum_k (au Fu + al Fl) / sum_k (au + al), F_a = sum (U w + L w') / sum (U + L).
double SpecFormula(const FlsModel& m, const std::vector<double>& x, std::vector<double>* xi_upper = nullptr,
                   std::vector<double>* xi_lower = nullptr) {
  const size_t rules = m.upper_rules.size();
  if (xi_upper) xi_upper->assign(rules, 0.0);
  if (xi_lower) xi_lower->assign(rules, 0.0);
  double total = 0.0;
  for (const FlsSlice& s : m.slices) total += s.lower_level + s.upper_level;
  double y = 0.0;
  for (const FlsSlice& s : m.slices) {
    for (double a : {s.lower_level, s.upper_level}) {
      std::vector<double> fu(rules), fl(rules);
      double num = 0.0, den = 0.0;
      for (size_t l = 0; l < rules; ++l) {
        const std::vector<size_t> j = RuleIndices(m, l);
        fu[l] = fl[l] = 1.0;
        for (size_t i = 0; i < m.inputs.size(); ++i) {
          const FlsInput& in = m.inputs[i];
          const double dist = std::fabs(Clamp(x[i], in.centres) - in.centres[j[i]]);
          fu[l] *= 1.0 - std::pow(std::min(1.0, dist / in.upper_widths[j[i]]), 1.0 / a);
          fl[l] *= 1.0 - std::pow(std::min(1.0, dist / in.lower_widths[j[i]]), a);
        }
        num += fu[l] * m.upper_rules[l] + fl[l] * m.lower_rules[l];
        den += fu[l] + fl[l];
      }
      if (den == 0.0) continue;
      y += a * num / den / total;
      for (size_t l = 0; l < rules; ++l) {
        if (xi_upper) (*xi_upper)[l] += a * fu[l] / den / total;
        if (xi_lower) (*xi_lower)[l] += a * fl[l] / den / total;
      }
    }
  }
  return y;
}

// --- Helpers. ---

const std::vector<FlsSlice> kT3Slices = {{0.2, 0.4}, {0.5, 0.7}, {0.8, 1.0}};

// --- Tests. ---

TEST(FlsEvaluator, T1EqualsTakagiSugeno) {
  std::mt19937_64 rng(1);
  for (const std::vector<int>& mfs : {std::vector<int>{5, 5}, {3}, {4, 2, 3}, {1, 5}}) {
    const FlsModel m = RandomModel(FlsType::kT1, mfs, {{1.0, 1.0}}, &rng);
    FlsEvaluator eval(m);
    auto pts = RandomPoints(m.NumInputs(), 300, &rng);
    pts.push_back(std::vector<double>(mfs.size(), 0.0));
    for (size_t i = 0; i < mfs.size(); ++i) pts.back()[i] = m.inputs[i].centres[0];  // exactly at centres
    for (const auto& x : pts) EXPECT_NEAR(eval.Evaluate(x.data()), TakagiSugeno(m, x), 1e-14);
  }
}

TEST(FlsEvaluator, T2AndT3MatchTheSpecFormula) {
  std::mt19937_64 rng(2);
  const std::vector<std::vector<FlsSlice>> slice_sets = {
      {{1.0, 1.0}},                                   // T2
      kT3Slices,                                      // default T3: 6 distinct levels (8 lanes)
      {{0.3, 0.9}},                                   // 2 levels
      {{0.25, 0.5}, {0.5, 1.0}},                      // 3 levels, shared 0.5
      {{0.1, 0.3}, {0.45, 0.6}, {0.65, 0.8}, {0.9, 0.95}, {0.97, 1.0}},  // 10 levels: general kernel
  };
  for (const auto& slices : slice_sets) {
    const FlsType type = slices.size() == 1 && slices[0].lower_level == 1.0 ? FlsType::kT2 : FlsType::kT3;
    // {8, 8}: at times more than 8 active upper MFs on the two inputs together (two rows of slots on AVX-512).
    for (const std::vector<int>& mfs : {std::vector<int>{5, 5}, {3, 4, 2}, {6}, {8, 8}, {2, 7}}) {
      const FlsModel m = RandomModel(type, mfs, slices, &rng);
      FlsEvaluator eval(m);
      for (const auto& x : RandomPoints(m.NumInputs(), 200, &rng)) {
        EXPECT_NEAR(eval.Evaluate(x.data()), SpecFormula(m, x), 1e-13);
      }
    }
  }
}

TEST(FlsEvaluator, T2WithTiedFootprintEqualsT1) {
  std::mt19937_64 rng(3);
  FlsModel t1 = RandomModel(FlsType::kT1, {5, 4}, {{1.0, 1.0}}, &rng);
  FlsModel t2 = t1;
  t2.type = FlsType::kT2;
  FlsEvaluator e1(t1), e2(t2);
  for (const auto& x : RandomPoints(2, 300, &rng)) EXPECT_NEAR(e2.Evaluate(x.data()), e1.Evaluate(x.data()), 1e-15);
}

TEST(FlsEvaluator, T3WithLevelsAtOneAndTiedFootprintEqualsT1) {
  std::mt19937_64 rng(4);
  FlsModel t1 = RandomModel(FlsType::kT1, {5, 5}, {{1.0, 1.0}}, &rng);
  FlsModel t3 = t1;
  t3.type = FlsType::kT3;
  t3.slices = {{1.0, 1.0}, {1.0, 1.0}, {1.0, 1.0}};
  FlsEvaluator e1(t1), e3(t3);
  for (const auto& x : RandomPoints(2, 300, &rng)) EXPECT_NEAR(e3.Evaluate(x.data()), e1.Evaluate(x.data()), 1e-15);
}

TEST(FlsEvaluator, ConstantConsequentsGiveTheConstantAtEveryLevelSet) {
  std::mt19937_64 rng(5);
  FlsModel m = RandomModel(FlsType::kT3, {5, 5}, kT3Slices, &rng);
  for (double& w : m.upper_rules) w = 0.375;
  for (double& w : m.lower_rules) w = 0.375;
  FlsEvaluator eval(m);
  for (const auto& x : RandomPoints(2, 200, &rng)) EXPECT_NEAR(eval.Evaluate(x.data()), 0.375, 1e-15);
}

// Widths equal to the spacing: at a grid point only one MF per input is active, so y is that rule's
// consequent. Consequent l = l identifies the rule: (j0, j1) -> j0 * N1 + j1.
TEST(FlsEvaluator, RulesEnumerateTheGridLastInputFastest) {
  FlsModel m = FlsModel::MakeGrid(FlsType::kT2, {"a", "b"}, {{0.0, 4.0}, {0.0, 2.0}}, {5, 3}, 1.0, 1.0);
  for (size_t l = 0; l < m.upper_rules.size(); ++l) m.upper_rules[l] = m.lower_rules[l] = static_cast<double>(l);
  FlsEvaluator eval(m);
  for (int j0 = 0; j0 < 5; ++j0) {
    for (int j1 = 0; j1 < 3; ++j1) {
      const double x[2] = {m.inputs[0].centres[j0], m.inputs[1].centres[j1]};
      EXPECT_EQ(eval.Evaluate(x), j0 * 3 + j1);
    }
  }
}

TEST(FlsEvaluator, InputsAreClampedToTheCentreRange) {
  std::mt19937_64 rng(6);
  FlsModel m = RandomModel(FlsType::kT3, {4, 3}, kT3Slices, &rng);  // centres[0] > centres[1]: unsorted
  FlsEvaluator eval(m);
  double lo[2], hi[2];
  for (int i = 0; i < 2; ++i) {
    const auto& c = m.inputs[static_cast<size_t>(i)].centres;
    lo[i] = *std::min_element(c.begin(), c.end());
    hi[i] = *std::max_element(c.begin(), c.end());
  }
  const double below[2] = {lo[0] - 3.0, lo[1] - 0.01}, at_lo[2] = {lo[0], lo[1]};
  const double above[2] = {hi[0] + 1e6, std::numeric_limits<double>::infinity()}, at_hi[2] = {hi[0], hi[1]};
  EXPECT_EQ(eval.Evaluate(below), eval.Evaluate(at_lo));
  EXPECT_EQ(eval.Evaluate(above), eval.Evaluate(at_hi));
  EXPECT_NE(eval.Evaluate(at_lo), eval.Evaluate(at_hi));
}

TEST(FlsEvaluator, ZeroDenominatorGivesZeroAndIsCountedOncePerEvaluation) {
  // Supports of half-width 0.3 around centres 0, 1, 2 leave gaps: x = 0.5 fires nothing.
  for (FlsType type : {FlsType::kT1, FlsType::kT3}) {
    FlsModel m = FlsModel::MakeGrid(type, {"a", "b"}, {{0.0, 2.0}, {0.0, 2.0}}, {3, 3}, 0.3, 0.2);
    for (double& w : m.upper_rules) w = 1.0;
    for (double& w : m.lower_rules) w = 1.0;
    FlsLayout layout(m);
    FlsFlatParameters p(m);
    FlsWorkspace<double> ws(layout);
    FlsRegressor<double> reg(layout);
    const double gap[2] = {0.5, 1.0}, fine[2] = {1.0, 1.1};
    EXPECT_EQ(EvaluateFls(layout, p.View(), gap, &ws, &reg), 0.0);
    EXPECT_EQ(ws.zero_denominators, 1);
    for (size_t l = 0; l < reg.upper.size(); ++l) EXPECT_EQ(reg.upper[l] + reg.lower[l], 0.0);
    EXPECT_NEAR(EvaluateFls(layout, p.View(), fine, &ws, &reg), 1.0, 1e-15);
    EXPECT_EQ(ws.zero_denominators, 1);
    EXPECT_EQ(ws.evaluations, 2);
  }
}

TEST(FlsEvaluator, NanInputGivesNan) {
  std::mt19937_64 rng(7);
  const FlsModel m = RandomModel(FlsType::kT3, {5, 5}, kT3Slices, &rng);
  FlsEvaluator eval(m);
  FlsRegressor<double> reg(eval.layout());
  const double x[2] = {0.1, std::numeric_limits<double>::quiet_NaN()};
  EXPECT_TRUE(std::isnan(eval.Evaluate(x, &reg)));
  EXPECT_TRUE(std::isnan(reg.upper[0]));
  EXPECT_EQ(eval.workspace().zero_denominators, 0);
}

// y = xi_u . wbar + xi_l . wlow, and xi agrees with the definition's formula for the regressor.
TEST(FlsEvaluator, RegressorReproducesYAndTheSpecRegressor) {
  std::mt19937_64 rng(8);
  for (FlsType type : {FlsType::kT1, FlsType::kT2, FlsType::kT3}) {
    const auto slices = type == FlsType::kT3 ? kT3Slices : std::vector<FlsSlice>{{1.0, 1.0}};
    const FlsModel m = RandomModel(type, {5, 4}, slices, &rng);
    FlsEvaluator eval(m);
    FlsRegressor<double> reg(eval.layout());
    for (const auto& x : RandomPoints(2, 100, &rng)) {
      const double y = eval.Evaluate(x.data(), &reg);
      EXPECT_NEAR(y, RegressorDot(reg, m), 1e-15);
      std::vector<double> xu, xl;
      SpecFormula(m, x, &xu, &xl);
      for (size_t l = 0; l < xu.size(); ++l) {
        EXPECT_NEAR(reg.upper[l], xu[l], 1e-14);
        EXPECT_NEAR(reg.lower[l], xl[l], 1e-14);
      }
    }
  }
}

// The double overload (vectorised log/exp, dispatched by CPU) and the generic template give the same y.
TEST(FlsEvaluator, DoubleOverloadMatchesTheGenericTemplate) {
  std::mt19937_64 rng(9);
  const FlsModel m = RandomModel(FlsType::kT3, {5, 5}, kT3Slices, &rng);
  const FlsLayout layout(m);
  const FlsFlatParameters p(m);
  FlsWorkspace<double> ws1(layout), ws2(layout);
  for (const auto& x : RandomPoints(2, 300, &rng)) {
    EXPECT_NEAR(EvaluateFls(layout, p.View(), x.data(), &ws1), EvaluateFls<double>(layout, p.View(), x.data(), &ws2),
                1e-15);
  }
}

// On AVX-512, T1 / T2 on two inputs of at most 8 MFs run a dense kernel (src/fuzzy/avx512_dense_two_input.hpp)
// that must give the general kernel's bits: y, both regressor halves and the counters, on grids up to 8 x 8,
// unsorted centres, gaps (zero denominators), empty lower supports, points on centres and support ends, NaN.
TEST(FlsEvaluator, DenseTwoInputKernelGivesTheGeneralKernelsBits) {
  const FlsModel probe = FlsModel::MakeGrid(FlsType::kT1, {"a", "b"}, {{-2.0, 2.0}, {-2.0, 2.0}}, {5, 5}, 1.5, 1.5);
  if (!fls_internal::UsesDenseTwoInputKernel(FlsLayout(probe))) {
    GTEST_SKIP() << "no AVX-512: EvaluateFls is the general kernel itself";
  }
  std::mt19937_64 rng(10);
  std::uniform_int_distribution<int> pick(0, 99);
  const std::vector<std::vector<int>> grids = {{5, 5}, {3, 7}, {8, 8}, {1, 5}, {2, 2}, {5, 1}, {8, 1}, {1, 1}};
  int compared = 0;
  std::int64_t zero_denominators = 0;
  for (FlsType type : {FlsType::kT1, FlsType::kT2, FlsType::kT3}) {
    for (const std::vector<int>& mfs : grids) {
      for (double narrow : {1.0, 0.3}) {  // 0.3: supports with gaps
        FlsModel m = RandomModel(type, mfs, {{1.0, 1.0}}, &rng);
        for (FlsInput& in : m.inputs) {
          for (double& w : in.upper_widths) w *= narrow;
          for (double& w : in.lower_widths) w *= narrow;
        }
        const FlsLayout layout(m);
        ASSERT_TRUE(fls_internal::UsesDenseTwoInputKernel(layout));
        const FlsFlatParameters p(m);
        FlsWorkspace<double> ws_dense(layout), ws_general(layout);
        FlsRegressor<double> reg_dense(layout), reg_general(layout);
        std::vector<std::vector<double>> pts = RandomPoints(2, 400, &rng);
        for (auto& x : pts) {
          for (int i = 0; i < 2; ++i) {
            const FlsInput& in = m.inputs[static_cast<size_t>(i)];
            const size_t j = static_cast<size_t>(pick(rng) % in.NumMfs());
            const int r = pick(rng);
            if (r < 10) x[i] = in.centres[j];
            if (r >= 10 && r < 15) x[i] = in.centres[j] + in.upper_widths[j];
            if (r >= 15 && r < 20) x[i] = in.centres[j] - in.lower_widths[j];
            if (r >= 20 && r < 25) x[i] = std::nextafter(in.centres[j] + in.upper_widths[j], 0.0);
          }
        }
        pts.push_back({std::numeric_limits<double>::quiet_NaN(), 0.0});
        for (size_t k = 0; k < pts.size(); ++k) {
          FlsRegressor<double>* rd = k % 2 == 0 ? &reg_dense : nullptr;
          FlsRegressor<double>* rg = k % 2 == 0 ? &reg_general : nullptr;
          const double yd = EvaluateFls(layout, p.View(), pts[k].data(), &ws_dense, rd);
          const double yg = fls_internal::EvaluateFlsGeneralKernel(layout, p.View(), pts[k].data(), &ws_general, rg);
          ASSERT_EQ(std::memcmp(&yd, &yg, sizeof yd), 0) << yd << " vs " << yg << " at point " << k;
          if (rd != nullptr) {
            ASSERT_EQ(std::memcmp(rd->upper.data(), rg->upper.data(), rd->upper.size() * sizeof(double)), 0);
            ASSERT_EQ(std::memcmp(rd->lower.data(), rg->lower.data(), rd->lower.size() * sizeof(double)), 0);
          }
          ++compared;
        }
        EXPECT_EQ(ws_dense.zero_denominators, ws_general.zero_denominators);
        EXPECT_EQ(ws_dense.evaluations, ws_general.evaluations);
        zero_denominators += ws_dense.zero_denominators;
      }
    }
  }
  EXPECT_EQ(compared, 3 * 8 * 2 * 401);
  EXPECT_GT(zero_denominators, 100);  // the gapped grids were met
}

// A consequent that is not finite (an adaptation gone wrong) reaches y only through the rules the point
// spans, in the dense kernel as in the general one.
TEST(FlsEvaluator, DenseTwoInputKernelReadsOnlyTheSpannedRules) {
  FlsModel m = FlsModel::MakeGrid(FlsType::kT2, {"a", "b"}, {{-2.0, 2.0}, {-2.0, 2.0}}, {5, 5}, 1.5, 1.0);
  for (size_t l = 0; l < m.upper_rules.size(); ++l) m.upper_rules[l] = m.lower_rules[l] = 0.5;
  m.upper_rules[24] = std::numeric_limits<double>::quiet_NaN();  // rule (4, 4): centres (2, 2)
  m.lower_rules[24] = std::numeric_limits<double>::infinity();
  const FlsLayout layout(m);
  const FlsFlatParameters p(m);
  FlsWorkspace<double> ws(layout);
  const double far[2] = {0.2, 0.3}, near[2] = {1.9, 1.8};
  EXPECT_NEAR(EvaluateFls(layout, p.View(), far, &ws), 0.5, 1e-15);
  EXPECT_NEAR(fls_internal::EvaluateFlsGeneralKernel(layout, p.View(), far, &ws), 0.5, 1e-15);
  EXPECT_TRUE(std::isnan(EvaluateFls(layout, p.View(), near, &ws)));
  EXPECT_TRUE(std::isnan(fls_internal::EvaluateFlsGeneralKernel(layout, p.View(), near, &ws)));
}

// Stage 1's register compaction (AVX-512) against a scalar reference: every pair of active sets for 8 + 8
// MFs, and 300 random pairs for every other pair of counts 1..8 (x = 0, centres 1 + j / 64, width 2 makes MF j
// active, 0.5 inactive).
TEST(FlsEvaluator, TwoInputCompactionKeepsTheActiveMfsInOrder) {
  std::mt19937_64 rng(12);
  int checked = 0;
  for (int n0 = 1; n0 <= 8; ++n0) {
    for (int n1 = 1; n1 <= 8; ++n1) {
      const int patterns = n0 == 8 && n1 == 8 ? 1 << 16 : 300;
      for (int k = 0; k < patterns; ++k) {
        const unsigned set = n0 == 8 && n1 == 8 ? static_cast<unsigned>(k) : static_cast<unsigned>(rng());
        const int mfs[2] = {n0, n1};
        std::vector<double> c, w;
        for (int i = 0; i < 2; ++i) {
          for (int j = 0; j < mfs[i]; ++j) {
            c.push_back(1.0 + j / 64.0);
            w.push_back((set >> (8 * i + j)) & 1 ? 2.0 : 0.5);
          }
        }
        const double x[2] = {0.0, 0.0};
        double diff[16], width[16];
        int index[16], count[2];
        if (!fls_internal::CompactTwoInputsForTest(x, c.data(), w.data(), mfs, diff, width, index, count)) {
          GTEST_SKIP() << "no AVX-512: stage 1 is the scalar loop only";
        }
        int s = 0;
        for (int i = 0; i < 2; ++i) {
          int active = 0;
          for (int j = 0; j < mfs[i]; ++j) {
            const size_t m = static_cast<size_t>(i * n0 + j);
            if (!(std::fabs(x[i] - c[m]) < w[m])) continue;
            ASSERT_EQ(index[s], j) << n0 << "x" << n1 << " set " << set;
            ASSERT_EQ(diff[s], std::fabs(x[i] - c[m]));
            ASSERT_EQ(width[s], w[m]);
            ++s;
            ++active;
          }
          ASSERT_EQ(count[i], active);
        }
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, (1 << 16) + 63 * 300);
}

// T3 on two wide-support 8-MF inputs: often more than 8 active MFs on both footprint sides (stage 1's second
// row on AVX-512), checked against the formula of docs/definitions.md.
TEST(FlsEvaluator, TwoInputsWithManyActiveMfsMatchTheSpecFormula) {
  std::mt19937_64 rng(13);
  FlsModel m = RandomModel(FlsType::kT3, {8, 8}, kT3Slices, &rng);
  for (FlsInput& in : m.inputs) {
    for (double& w : in.upper_widths) w *= 3.0;
    for (double& w : in.lower_widths) w *= 3.0;
  }
  FlsEvaluator eval(m);
  int upper_rows2 = 0, lower_rows2 = 0;
  for (const auto& x : RandomPoints(2, 400, &rng)) {
    EXPECT_NEAR(eval.Evaluate(x.data()), SpecFormula(m, x), 1e-13);
    int up = 0, lo = 0;
    for (size_t i = 0; i < 2; ++i) {
      const FlsInput& in = m.inputs[i];
      const double xi = Clamp(x[i], in.centres);
      for (size_t j = 0; j < in.centres.size(); ++j) {
        up += std::fabs(xi - in.centres[j]) < in.upper_widths[j];
        lo += std::fabs(xi - in.centres[j]) < in.lower_widths[j];
      }
    }
    upper_rows2 += up > 8;
    lower_rows2 += lo > 8;
  }
  EXPECT_GT(upper_rows2, 100);
  EXPECT_GT(lower_rows2, 100);
}

// --- Derivatives: Jets against central finite differences. ---

using Jet = ceres::Jet<double, 1>;

struct FlatModel {  // every parameter of a model in the evaluator's flat order
  std::vector<double> centres, upper_widths, lower_widths, upper_rules, lower_rules;
  std::vector<std::vector<double>*> Arrays() { return {&centres, &upper_widths, &lower_widths, &upper_rules, &lower_rules}; }
};

double EvaluateFlat(const FlsLayout& layout, const FlatModel& f, const std::vector<double>& x) {
  FlsWorkspace<double> ws(layout);
  const FlsParameters<double> p{f.centres.data(), f.upper_widths.data(), f.lower_widths.data(), f.upper_rules.data(),
                                f.lower_rules.data()};
  return EvaluateFls(layout, p, x.data(), &ws);
}

// dy/d(parameter k of array a) by a Jet seeded on that parameter.
double JetDerivative(const FlsLayout& layout, const FlatModel& f, const std::vector<double>& x, size_t a, size_t k,
                     FlsWorkspace<Jet>* ws) {
  FlatModel copy = f;
  std::vector<std::vector<Jet>> arrays;
  std::vector<std::vector<double>*> src = copy.Arrays();
  for (size_t i = 0; i < src.size(); ++i) {
    std::vector<Jet> v;
    for (size_t j = 0; j < src[i]->size(); ++j) v.push_back(i == a && j == k ? Jet((*src[i])[j], 0) : Jet((*src[i])[j]));
    arrays.push_back(v);
  }
  const FlsParameters<Jet> p{arrays[0].data(), arrays[1].data(), arrays[2].data(), arrays[3].data(), arrays[4].data()};
  std::vector<Jet> xj;
  for (double v : x) xj.push_back(Jet(v));
  const Jet y = EvaluateFls(layout, p, xj.data(), ws);
  EXPECT_NEAR(y.a, EvaluateFlat(layout, f, x), 1e-14);
  return y.v[0];
}

void CheckDerivatives(const FlsModel& m, const std::vector<double>& x, bool x_at_a_centre) {
  const FlsLayout layout(m);
  FlsWorkspace<Jet> ws(layout);
  const FlsFlatParameters flat(m);
  FlatModel f{flat.centres, flat.upper_widths, flat.lower_widths, flat.upper_rules, flat.lower_rules};
  const char* names[] = {"centres", "upper_widths", "lower_widths", "upper_rules", "lower_rules"};
  // T1 reads only the upper arrays (the lower ones are tied to them).
  const size_t num_arrays = m.type == FlsType::kT1 ? 4 : 5;
  for (size_t a = 0; a < num_arrays; ++a) {
    if (m.type == FlsType::kT1 && a == 2) continue;
    for (size_t k = 0; k < f.Arrays()[a]->size(); ++k) {
      const double jet = JetDerivative(layout, f, x, a, k, &ws);
      ASSERT_TRUE(std::isfinite(jet)) << names[a] << "[" << k << "]";
      // A centre that x sits on is a kink of |x - c| (derivative taken as 0 there): no finite difference.
      if (a == 0 && x_at_a_centre) {
        bool on_it = false;
        for (int i = 0; i < layout.NumInputs(); ++i) {
          const int off = layout.mf_offset[static_cast<size_t>(i)];
          on_it = on_it || (static_cast<int>(k) >= off && static_cast<int>(k) < off + layout.mfs[static_cast<size_t>(i)] &&
                            x[static_cast<size_t>(i)] == f.centres[k]);
        }
        if (on_it) continue;
      }
      const double v = (*f.Arrays()[a])[k];
      const double h = 1e-6 * std::max(1.0, std::fabs(v));
      FlatModel plus = f, minus = f;
      (*plus.Arrays()[a])[k] = v + h;
      (*minus.Arrays()[a])[k] = v - h;
      const double fd = (EvaluateFlat(layout, plus, x) - EvaluateFlat(layout, minus, x)) / (2.0 * h);
      EXPECT_NEAR(jet, fd, 2e-7 * std::max(1.0, std::fabs(fd))) << names[a] << "[" << k << "]";
    }
  }
}

// Points away from the kinks at support ends (|x - c| = w), where one-sided slopes differ.
bool NearAKink(const FlsModel& m, const std::vector<double>& x) {
  for (size_t i = 0; i < m.inputs.size(); ++i) {
    const FlsInput& in = m.inputs[i];
    const double xi = Clamp(x[i], in.centres);
    if (xi != x[i]) return true;  // the clamp is a kink too
    for (size_t j = 0; j < in.centres.size(); ++j) {
      const double d = std::fabs(xi - in.centres[j]);
      if (std::fabs(d - in.upper_widths[j]) < 1e-3 || std::fabs(d - in.lower_widths[j]) < 1e-3 || d < 1e-3) return true;
    }
  }
  return false;
}

TEST(FlsEvaluatorJet, DerivativesMatchCentralDifferences) {
  std::mt19937_64 rng(10);
  for (FlsType type : {FlsType::kT1, FlsType::kT2, FlsType::kT3}) {
    const auto slices = type == FlsType::kT3 ? kT3Slices : std::vector<FlsSlice>{{1.0, 1.0}};
    const FlsModel m = RandomModel(type, {4, 3}, slices, &rng);
    int checked = 0;
    for (const auto& x : RandomPoints(2, 40, &rng)) {
      if (NearAKink(m, x) || checked == 6) continue;
      SCOPED_TRACE(testing::Message() << FlsTypeToString(type) << " at (" << x[0] << ", " << x[1] << ")");
      CheckDerivatives(m, x, false);
      ++checked;
    }
    EXPECT_EQ(checked, 6);
  }
}

TEST(FlsEvaluatorJet, PointsExactlyAtCentresGiveFiniteDerivatives) {
  std::mt19937_64 rng(11);
  for (FlsType type : {FlsType::kT1, FlsType::kT2, FlsType::kT3}) {
    const auto slices = type == FlsType::kT3 ? kT3Slices : std::vector<FlsSlice>{{1.0, 1.0}};
    const FlsModel m = RandomModel(type, {4, 3}, slices, &rng);
    // x on the second centre of input 0 (inside the range) and between MFs on input 1.
    const std::vector<double> x = {m.inputs[0].centres[2], 0.5 * (m.inputs[1].centres[1] + m.inputs[1].centres[2])};
    SCOPED_TRACE(FlsTypeToString(type));
    CheckDerivatives(m, x, true);
  }
}

TEST(FlsEvaluatorJet, DerivativeWithRespectToTheInput) {
  std::mt19937_64 rng(12);
  const FlsModel m = RandomModel(FlsType::kT3, {5, 5}, kT3Slices, &rng);
  const FlsLayout layout(m);
  const FlsFlatParameters flat(m);
  std::vector<Jet> c, wu, wl, ru, rl;
  for (double v : flat.centres) c.push_back(Jet(v));
  for (double v : flat.upper_widths) wu.push_back(Jet(v));
  for (double v : flat.lower_widths) wl.push_back(Jet(v));
  for (double v : flat.upper_rules) ru.push_back(Jet(v));
  for (double v : flat.lower_rules) rl.push_back(Jet(v));
  const FlsParameters<Jet> p{c.data(), wu.data(), wl.data(), ru.data(), rl.data()};
  FlsWorkspace<Jet> ws(layout);
  FlsEvaluator eval(m);
  int checked = 0;
  for (const auto& x : RandomPoints(2, 30, &rng)) {
    if (NearAKink(m, x)) continue;
    const Jet xj[2] = {Jet(x[0], 0), Jet(x[1])};
    const double h = 1e-6;
    const double xp[2] = {x[0] + h, x[1]}, xm[2] = {x[0] - h, x[1]};
    const double fd = (eval.Evaluate(xp) - eval.Evaluate(xm)) / (2 * h);
    EXPECT_NEAR(EvaluateFls(layout, p, xj, &ws).v[0], fd, 2e-7 * std::max(1.0, std::fabs(fd)));
    ++checked;
  }
  EXPECT_GT(checked, 10);
}

}  // namespace
}  // namespace t3tune
