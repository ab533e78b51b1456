// The baselines beside every fit (baseline_models.hpp) and the differentiator window chosen from the data
// (ChooseDifferentiatorWindow, ident_data.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "t3tune/ident/baseline_models.hpp"
#include "t3tune/ident/dataset_generator.hpp"
#include "t3tune/ident/gaussian_sampler.hpp"
#include "t3tune/ident/ident_data.hpp"
#include "t3tune/ident/identify.hpp"

namespace t3tune {
namespace {

double Cubic(const double* x) { return 1.0 - 2.0 * x[0] + 0.5 * x[1] * x[2] + 0.3 * x[0] * x[0] * x[2] - x[1] * x[1] * x[1]; }

IdentData CubicData(int count) {
  GaussianSampler rng(5);
  IdentData d;
  d.source = "cubic";
  d.input_names = {"a", "b", "c"};
  for (int k = 0; k < count; ++k) {
    const double x[3] = {rng.Uniform(-2.0, 3.0), rng.Uniform(-1.0, 1.0), rng.Uniform(0.0, 4.0)};
    d.x.insert(d.x.end(), x, x + 3);
    d.y.push_back(Cubic(x));
    d.t.push_back(0.01 * k);
    d.validation.push_back(k % 5 == 4);
  }
  d.z3 = d.z3_smooth = d.z2 = d.u1 = std::vector<double>(static_cast<size_t>(count), 0.0);
  d.Finalise();
  return d;
}

TEST(IdentBaseline, PolynomialReproducesACubicAndCountsItsTerms) {
  const IdentData d = CubicData(400);
  const PolynomialBaseline p3 = FitPolynomialBaseline(d, 3, 0.0);
  EXPECT_EQ(p3.NumTerms(), 20);  // C(3 + 3, 3) monomials of degree <= 3 in 3 inputs
  const double x[3] = {2.5, -0.7, 3.3};  // off the samples, inside the range
  EXPECT_NEAR(p3.Evaluate(x), Cubic(x), 1e-9);
  // Degree 2 cannot: its training residual is positive, and the ridge only raises it.
  const PolynomialBaseline p2 = FitPolynomialBaseline(d, 2, 0.0);
  EXPECT_EQ(p2.NumTerms(), 10);
  EXPECT_GT(std::abs(p2.Evaluate(x) - Cubic(x)), 1e-3);
  // The mean predictor: the training mean, computed here.
  double sum = 0.0;
  int n = 0;
  for (int k = 0; k < d.NumSamples(); ++k) {
    if (!d.validation[static_cast<size_t>(k)]) {
      sum += d.y[static_cast<size_t>(k)];
      ++n;
    }
  }
  EXPECT_DOUBLE_EQ(MeanBaseline(d), sum / n);
}

TEST(IdentBaseline, ReportedBesideTheFit) {
  const IdentData d = CubicData(400);
  IdentifyOptions o;
  o.inputs = d.input_names;
  o.type = FlsType::kT1;
  o.max_iterations = 5;
  o.baseline_ridge = 0.0;  // the default 1e-6 ridge biases the exact cubic by ~1e-5
  IdentifySummary s;
  FitIdentData(d, o, &s);
  ASSERT_EQ(s.baselines.size(), 2u);
  EXPECT_EQ(s.baselines[0].name, "mean");
  EXPECT_LT(s.baselines[1].validation_rmse, 1e-9);  // the cubic baseline is exact here
  EXPECT_GT(s.validation_rmse, s.baselines[1].validation_rmse);
  EXPECT_LT(s.validation_rmse, s.baselines[0].validation_rmse);
}

// GCV picks a wider window for noisier states, and its minimum estimates the measurement noise variance
// (the residual of a good smoother is the noise; GCV corrects for the fitted degrees of freedom).
TEST(IdentDifferentiatorWindow, WiderForNoisierStatesAndGcvEstimatesTheNoise) {
  double chosen[2];
  const double variance[2] = {1e-6, 1e-3};
  for (int i = 0; i < 2; ++i) {
    DatasetOptions g;
    g.num_experiments = 20;
    g.measurement_noise_variance = variance[i];
    g.seed = 3;
    const IdentLog log = ParseIdentLog(FormatCsv(GenerateDataset(g, SyntheticRobot("smooth"))), "noise log");
    const DifferentiatorWindowChoice c = ChooseDifferentiatorWindow(log, 2);
    chosen[i] = c.chosen;
    const double best = *std::min_element(c.gcv.begin(), c.gcv.end());
    std::printf("measurement variance %g: half-window %g, GCV min %.3g\n", variance[i], c.chosen, best);
    EXPECT_GT(best, 0.7 * variance[i]);
    EXPECT_LT(best, 1.5 * variance[i]);
  }
  EXPECT_GT(chosen[1], chosen[0]);
}

}  // namespace
}  // namespace t3tune
