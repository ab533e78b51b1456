// First-order (Takagi-Sugeno) consequents and the output readings of the evaluator (docs/evaluator.md),
// against values derived by hand and an independent, plainly written reference.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include <ceres/jet.h>

#include "t3tune/fuzzy/fls_evaluator.hpp"
#include "t3tune/fuzzy/fls_model.hpp"
#include "fls_test_models.hpp"

namespace t3tune {
namespace {

using namespace fls_test;

// Rule l's consequent at x: the constant, or c0 + sum_j c_j x_j of the clamped inputs.
double RuleValue(const FlsModel& m, const std::vector<double>& rules, size_t l, const std::vector<double>& x) {
  if (m.consequent_order == ConsequentOrder::kConstant) return rules[l];
  const size_t terms = m.inputs.size() + 1;
  double w = rules[l * terms];
  for (size_t i = 0; i < m.inputs.size(); ++i) w += rules[l * terms + 1 + i] * Clamp(x[i], m.inputs[i].centres);
  return w;
}

// Every MF, every rule, std::pow; each slice's two outputs weighted as the reading says:
// y = sum_k (gu_k Fu_k + gl_k Fl_k) / sum_k (gu_k + gl_k).
double Reference(const FlsModel& m, const std::vector<double>& x) {
  double y = 0.0, total = 0.0;
  for (const FlsSlice& s : m.slices) {
    double g_lower = s.lower_level, g_upper = s.upper_level;  // own-level
    if (m.output_reading == OutputReading::kInverseLevel) {
      g_lower = 1.0 / s.lower_level;
      g_upper = 1.0 / s.upper_level;
    } else if (m.output_reading == OutputReading::kCrossWeighted) {
      g_lower = s.upper_level;
      g_upper = s.lower_level;
    }
    total += g_lower + g_upper;
    for (const auto& [a, g] : {std::pair<double, double>{s.lower_level, g_lower}, {s.upper_level, g_upper}}) {
      double num = 0.0, den = 0.0;
      for (size_t l = 0; l < static_cast<size_t>(m.NumRules()); ++l) {
        const std::vector<size_t> j = RuleIndices(m, l);
        double fu = 1.0, fl = 1.0;
        for (size_t i = 0; i < m.inputs.size(); ++i) {
          const FlsInput& in = m.inputs[i];
          const double dist = std::fabs(Clamp(x[i], in.centres) - in.centres[j[i]]);
          fu *= 1.0 - std::pow(std::min(1.0, dist / in.upper_widths[j[i]]), 1.0 / a);
          fl *= 1.0 - std::pow(std::min(1.0, dist / in.lower_widths[j[i]]), a);
        }
        num += fu * RuleValue(m, m.upper_rules, l, x) + fl * RuleValue(m, m.lower_rules, l, x);
        den += fu + fl;
      }
      if (den != 0.0) y += g * num / den;
    }
  }
  return y / total;
}

// One input, MFs at 0 and 1 of half-width 1: at x = 0.25 the upper memberships are 0.75 and 0.25.
FlsModel TinyModel(FlsType type) {
  FlsModel m;
  m.type = type;
  m.slices = FlsModel::DefaultSlices(type);
  m.consequent_order = ConsequentOrder::kFirstOrder;
  m.inputs = {{"x", {0.0, 1.0}, {1.0, 1.0}, {1.0, 1.0}}};
  m.upper_rules = {1.0, 2.0, -1.0, 4.0};  // rule 0: 1 + 2 x, rule 1: -1 + 4 x
  m.lower_rules = m.upper_rules;
  return m;
}

TEST(FlsFirstOrder, T1GoldenValueByHand) {
  // x = 0.25: rule values 1 + 2 (0.25) = 1.5 and -1 + 4 (0.25) = 0; y = 0.75 * 1.5 + 0.25 * 0 = 1.125.
  FlsEvaluator eval(TinyModel(FlsType::kT1));
  const double x = 0.25;
  EXPECT_EQ(eval.Evaluate(&x), 1.125);
  // Outside the centre range the input is clamped (to 1): rule 1 alone, -1 + 4 * 1 = 3.
  const double far = 7.0;
  EXPECT_EQ(eval.Evaluate(&far), 3.0);
}

TEST(FlsFirstOrder, T2GoldenValueByHand) {
  // Lower widths 0.5: at x = 0.25 the lower memberships are 1 - 0.25/0.5 = 0.5 and 0 (outside).
  // Lower rules: rule 0: 0 + 4 x = 1, rule 1: 3 + 0 x = 3.
  // y = (0.75 * 1.5 + 0.25 * 0 + 0.5 * 1 + 0 * 3) / (0.75 + 0.25 + 0.5 + 0) = 1.625 / 1.5.
  FlsModel m = TinyModel(FlsType::kT2);
  m.inputs[0].lower_widths = {0.5, 0.5};
  m.lower_rules = {0.0, 4.0, 3.0, 0.0};
  FlsEvaluator eval(m);
  const double x = 0.25;
  EXPECT_NEAR(eval.Evaluate(&x), 1.625 / 1.5, 1e-15);
}

TEST(FlsFirstOrder, ZeroSlopesGiveTheConstantModelsBits) {
  std::mt19937_64 rng(21);
  for (FlsType type : {FlsType::kT1, FlsType::kT2, FlsType::kT3}) {
    const FlsModel constant = RandomModel(type, {4, 3}, FlsModel::DefaultSlices(type), &rng, ConsequentOrder::kConstant);
    const FlsModel ts = constant.WithFirstOrderConsequents();
    ASSERT_EQ(ts.upper_rules.size(), constant.upper_rules.size() * 3);
    const FlsLayout lc(constant), lt(ts);
    const FlsFlatParameters pc(constant), pt(ts);
    FlsWorkspace<double> wc(lc), wt(lt), wd(lc);
    FlsRegressor<double> rc(lc), rt(lt);
    for (const auto& x : RandomPoints(2, 300, &rng)) {
      // The first-order path is the portable kernel: the same bits as the constant model through it ...
      const double yc = EvaluateFls<double>(lc, pc.View(), x.data(), &wc, &rc);
      const double yt = EvaluateFls(lt, pt.View(), x.data(), &wt, &rt);
      EXPECT_EQ(std::memcmp(&yc, &yt, sizeof yc), 0) << yc << " vs " << yt;
      for (size_t l = 0; l < rc.upper.size(); ++l) {
        EXPECT_EQ(rt.upper[3 * l], rc.upper[l]);
        EXPECT_EQ(rt.lower[3 * l], rc.lower[l]);
      }
      // ... and within a few ulp of the CPU-dispatched kernel the constant model takes (vectorised log/exp).
      EXPECT_NEAR(yt, EvaluateFls(lc, pc.View(), x.data(), &wd), 1e-14);
    }
    EXPECT_EQ(wt.evaluations, 300);
  }
}

TEST(FlsFirstOrder, MatchesTheReferenceForEveryTypeAndReading) {
  std::mt19937_64 rng(22);
  for (FlsType type : {FlsType::kT1, FlsType::kT2, FlsType::kT3}) {
    for (OutputReading reading : {OutputReading::kOwnLevel, OutputReading::kInverseLevel, OutputReading::kCrossWeighted}) {
      for (const std::vector<int>& mfs : {std::vector<int>{5, 4}, {3, 2, 3}, {6}}) {
        FlsModel m = RandomModel(type, mfs, FlsModel::DefaultSlices(type), &rng, ConsequentOrder::kFirstOrder);
        m.output_reading = reading;
        FlsEvaluator eval(m);
        for (const auto& x : RandomPoints(m.NumInputs(), 100, &rng)) {
          EXPECT_NEAR(eval.Evaluate(x.data()), Reference(m, x), 1e-13);
        }
      }
    }
  }
}

// y = xi_u . wbar + xi_l . wlow over every term, and xi of a slope is xi of its rule times the clamped input.
TEST(FlsFirstOrder, RegressorReproducesY) {
  std::mt19937_64 rng(23);
  for (FlsType type : {FlsType::kT1, FlsType::kT2, FlsType::kT3}) {
    const FlsModel m = RandomModel(type, {4, 4}, FlsModel::DefaultSlices(type), &rng, ConsequentOrder::kFirstOrder);
    FlsEvaluator eval(m);
    FlsRegressor<double> reg(eval.layout());
    ASSERT_EQ(reg.upper.size(), m.upper_rules.size());
    for (const auto& x : RandomPoints(2, 100, &rng)) {
      const double y = eval.Evaluate(x.data(), &reg);
      EXPECT_NEAR(y, RegressorDot(reg, m), 1e-14);
      for (size_t l = 0; l < 16; ++l) {
        EXPECT_EQ(reg.upper[3 * l + 2], reg.upper[3 * l] * Clamp(x[1], m.inputs[1].centres));
      }
    }
  }
}

TEST(FlsFirstOrder, JetDerivativesOfTheSlopesAreTheRegressor) {
  using Jet = ceres::Jet<double, 1>;
  std::mt19937_64 rng(24);
  const FlsModel m =
      RandomModel(FlsType::kT3, {3, 3}, FlsModel::DefaultSlices(FlsType::kT3), &rng, ConsequentOrder::kFirstOrder);
  const FlsLayout layout(m);
  const FlsFlatParameters flat(m);
  FlsEvaluator eval(m);
  FlsRegressor<double> reg(layout);
  auto jets = [](const std::vector<double>& v) {
    std::vector<Jet> out;
    for (double d : v) out.push_back(Jet(d));
    return out;
  };
  std::vector<Jet> c = jets(flat.centres), wu = jets(flat.upper_widths), wl = jets(flat.lower_widths);
  std::vector<Jet> ru = jets(flat.upper_rules), rl = jets(flat.lower_rules);
  FlsWorkspace<Jet> ws(layout);
  for (const auto& x : RandomPoints(2, 10, &rng)) {
    eval.Evaluate(x.data(), &reg);
    const Jet xj[2] = {Jet(x[0]), Jet(x[1])};
    for (size_t k : {size_t{1}, size_t{5}, size_t{13}, size_t{26}}) {
      ru[k].v[0] = 1.0;
      const FlsParameters<Jet> p{c.data(), wu.data(), wl.data(), ru.data(), rl.data()};
      EXPECT_NEAR(EvaluateFls(layout, p, xj, &ws).v[0], reg.upper[k], 1e-14);
      ru[k].v[0] = 0.0;
    }
  }
}

TEST(FlsFirstOrder, ValidationNamesTheTermCount) {
  FlsModel m = TinyModel(FlsType::kT2);
  m.lower_rules.pop_back();
  std::string why;
  EXPECT_FALSE(m.IsValid(&why));
  EXPECT_EQ(why, "rules.lower: expected 4 entries (the rule grid times 2 first-order terms), got 3");
}

// --- The output readings of paper (23). ---

// One input, MFs at 0 and 1 with wu = wl = 1, x = 0.36 (distances 0.36 = 0.6^2 and 0.64 = 0.8^2), constant
// consequents wbar = (1, 3), wlow = (2, 4), slices (0.5, 1) and (1, 1): two distinct levels.
//   level 1:   U = L = (0.64, 0.36):  F_1 = (0.64 + 1.08 + 1.28 + 1.44) / 2 = 2.22
//   level 0.5: U = 1 - d^2 = (0.8704, 0.5904), L = 1 - d^0.5 = (0.4, 0.2):
//              F_0.5 = (0.8704 + 1.7712 + 0.8 + 0.8) / (0.8704 + 0.5904 + 0.4 + 0.2) = 4.2416 / 2.0608
// Slice 1's outputs are Fu = F_1, Fl = F_0.5; slice 2's both F_1. With y = sum (gu Fu + gl Fl) / sum (gu + gl):
//   own-level      (gu, gl) = (au, al):     y = (1 F_1 + 0.5 F_0.5 + 2 F_1) / 3.5
//   inverse-level  (gu, gl) = (1/au, 1/al): y = (1 F_1 + 2 F_0.5 + 2 F_1) / 5
//   cross-weighted (gu, gl) = (al, au):     y = (0.5 F_1 + 1 F_0.5 + 2 F_1) / 3.5
FlsModel ReadingModel(OutputReading reading) {
  FlsModel m;
  m.type = FlsType::kT3;
  m.slices = {{0.5, 1.0}, {1.0, 1.0}};
  m.inputs = {{"x", {0.0, 1.0}, {1.0, 1.0}, {1.0, 1.0}}};
  m.upper_rules = {1.0, 3.0};
  m.lower_rules = {2.0, 4.0};
  m.output_reading = reading;
  return m;
}

TEST(FlsOutputReading, GoldenValuesByHand) {
  const double f1 = 2.22, fh = 4.2416 / 2.0608, x = 0.36;
  const struct {
    OutputReading reading;
    double y;
  } cases[] = {{OutputReading::kOwnLevel, (3.0 * f1 + 0.5 * fh) / 3.5},
               {OutputReading::kInverseLevel, (3.0 * f1 + 2.0 * fh) / 5.0},
               {OutputReading::kCrossWeighted, (2.5 * f1 + fh) / 3.5}};
  for (const auto& c : cases) {
    SCOPED_TRACE(OutputReadingToString(c.reading));
    FlsEvaluator eval(ReadingModel(c.reading));
    EXPECT_NEAR(eval.Evaluate(&x), c.y, 1e-14);
  }
  // The three differ (so the test above tells them apart).
  EXPECT_GT(std::fabs(cases[0].y - cases[1].y), 1e-3);
  EXPECT_GT(std::fabs(cases[1].y - cases[2].y), 1e-3);
}

TEST(FlsOutputReading, EveryReadingMatchesTheReferenceAndItsRegressor) {
  std::mt19937_64 rng(25);
  const std::vector<std::vector<FlsSlice>> slice_sets = {
      FlsModel::DefaultSlices(FlsType::kT3), {{0.3, 0.9}}, {{0.25, 0.5}, {0.5, 1.0}},
      {{0.1, 0.3}, {0.45, 0.6}, {0.65, 0.8}, {0.9, 0.95}, {0.97, 1.0}}};
  for (OutputReading reading : {OutputReading::kOwnLevel, OutputReading::kInverseLevel, OutputReading::kCrossWeighted}) {
    for (const auto& slices : slice_sets) {
      FlsModel m = RandomModel(FlsType::kT3, {5, 4}, slices, &rng, ConsequentOrder::kConstant);
      m.output_reading = reading;
      FlsEvaluator eval(m);
      FlsRegressor<double> reg(eval.layout());
      for (const auto& x : RandomPoints(2, 100, &rng)) {
        const double y = eval.Evaluate(x.data(), &reg);
        EXPECT_NEAR(y, Reference(m, x), 1e-13);
        double dot = 0.0;
        for (size_t l = 0; l < m.upper_rules.size(); ++l) {
          dot += reg.upper[l] * m.upper_rules[l] + reg.lower[l] * m.lower_rules[l];
        }
        EXPECT_NEAR(y, dot, 1e-14);
      }
    }
  }
}

// T1 and T2 have the one slice (1, 1): every reading gives the same bits.
TEST(FlsOutputReading, OneSliceAtOneIsTheSameUnderEveryReading) {
  std::mt19937_64 rng(26);
  for (FlsType type : {FlsType::kT1, FlsType::kT2}) {
    FlsModel m = RandomModel(type, {5, 5}, {{1.0, 1.0}}, &rng, ConsequentOrder::kConstant);
    FlsEvaluator own(m);
    m.output_reading = OutputReading::kInverseLevel;
    FlsEvaluator inverse(m);
    m.output_reading = OutputReading::kCrossWeighted;
    FlsEvaluator cross(m);
    for (const auto& x : RandomPoints(2, 100, &rng)) {
      const double y = own.Evaluate(x.data());
      EXPECT_EQ(inverse.Evaluate(x.data()), y);
      EXPECT_EQ(cross.Evaluate(x.data()), y);
    }
  }
}

TEST(FlsOutputReading, NamesReadBack) {
  for (OutputReading r : {OutputReading::kOwnLevel, OutputReading::kInverseLevel, OutputReading::kCrossWeighted}) {
    OutputReading back = OutputReading::kOwnLevel;
    ASSERT_TRUE(StringToOutputReading(OutputReadingToString(r), &back));
    EXPECT_EQ(back, r);
  }
  EXPECT_EQ(OutputReadingNames(), "own-level, inverse-level, cross-weighted");
  EXPECT_EQ(ConsequentOrderNames(), "constant, first-order");
}

}  // namespace
}  // namespace t3tune
