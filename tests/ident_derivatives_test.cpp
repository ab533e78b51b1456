// The identification fit through its public entry point with the default (analytic) Jacobian: it takes the
// same Levenberg-Marquardt steps as the Jet Jacobian, and its result does not depend on the thread count.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "t3tune/ident/gaussian_sampler.hpp"
#include "t3tune/ident/identify.hpp"

namespace t3tune {
namespace {

// The benchmark's problem, smaller: sin(x1) + 0.5 x2^2 - 0.3 x1 x2 on [-2, 2]^2.
IdentData BenchData(int count) {
  GaussianSampler rng(77);
  IdentData d;
  d.source = "derivatives test";
  d.input_names = {"x1", "x2"};
  for (int k = 0; k < count; ++k) {
    const double a = rng.Uniform(-2.0, 2.0), b = rng.Uniform(-2.0, 2.0);
    d.x.insert(d.x.end(), {a, b});
    d.y.push_back(std::sin(a) + 0.5 * b * b - 0.3 * a * b);
    d.t.push_back(1e-3 * k);
    d.validation.push_back(k % 5 == 4);
  }
  d.z3 = d.z3_smooth = d.z2 = d.u1 = std::vector<double>(static_cast<size_t>(count), 0.0);
  d.Finalise();
  return d;
}

IdentifyOptions BenchOptions(bool projection) {
  IdentifyOptions o;
  o.type = FlsType::kT3;
  o.inputs = {"x1", "x2"};
  o.mfs = {5};
  o.variable_projection = projection;
  // Not 1.0: with wl = spacing the lower support of an MF ends exactly on its neighbour's centre, where the
  // sample at the range's end sits; there the membership has a kink and the two Jacobians may take
  // different one-sided slopes (rounding of a division), after which the LM paths separate.
  o.lower_width_factor = 0.9;
  o.split.validation_every = 0;
  o.max_iterations = 4;
  o.nested = false;  // one Levenberg-Marquardt fit: the steps compared are its steps
  return o;
}

TEST(IdentDerivatives, AnalyticAndJetJacobiansTakeTheSameSteps) {
  const IdentData d = BenchData(2000);
  for (bool projection : {true, false}) {
    SCOPED_TRACE(projection ? "variable projection" : "joint");
    IdentifyOptions o = BenchOptions(projection);
    IdentifySummary analytic, jet;
    FitIdentData(d, o, &analytic);
    o.derivatives = IdentDerivatives::kAutomatic;
    FitIdentData(d, o, &jet);
    ASSERT_EQ(analytic.solver.iterations.size(), jet.solver.iterations.size());
    ASSERT_GE(analytic.solver.iterations.size(), 4u);
    for (size_t k = 0; k < analytic.solver.iterations.size(); ++k) {
      const double a = analytic.solver.iterations[k].cost, j = jet.solver.iterations[k].cost;
      EXPECT_NEAR(a, j, 1e-9 * j) << "iteration " << k;
      EXPECT_EQ(analytic.solver.iterations[k].step_is_successful, jet.solver.iterations[k].step_is_successful);
    }
    EXPECT_LT(analytic.train_rmse, 0.8 * analytic.initial_train_rmse);  // the steps did something
  }
}

TEST(IdentDerivatives, FitDoesNotDependOnTheThreadCount) {
  const IdentData d = BenchData(3000);
  IdentifyOptions o = BenchOptions(true);
  o.lower_width_factor = 1.0;  // the defaults
  o.max_iterations = 10;
  IdentifySummary s1, s2;
  const FlsModel m1 = FitIdentData(d, o, &s1);
  o.num_threads = 2;
  const FlsModel m2 = FitIdentData(d, o, &s2);
  EXPECT_EQ(s1.solver.iterations.size(), s2.solver.iterations.size());
  EXPECT_EQ(s1.solver.final_cost, s2.solver.final_cost);
  for (size_t i = 0; i < m1.inputs.size(); ++i) {
    EXPECT_EQ(m1.inputs[i].centres, m2.inputs[i].centres);
    EXPECT_EQ(m1.inputs[i].upper_widths, m2.inputs[i].upper_widths);
    EXPECT_EQ(m1.inputs[i].lower_widths, m2.inputs[i].lower_widths);
  }
  EXPECT_EQ(m1.upper_rules, m2.upper_rules);
  EXPECT_EQ(m1.lower_rules, m2.lower_rules);
}

}  // namespace
}  // namespace t3tune
