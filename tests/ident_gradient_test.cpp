// Ceres' gradient checker (central differences) against the Jacobians of the identification costs:
// equation error (T1/T2/T3, with and without a robust loss, analytic and Jet shape derivatives), output
// error over a window (z3 fed back through the FLS, time as an input), and the variable-projection cost
// (analytic and Jet) at a zero-residual point (where Kaufman's Jacobian is the exact one): data from the
// model itself, consequents linear in the grid indices with wbar == wlow, so the smoothing, interaction and
// tie rows are 0 there too (they keep the inner solve well conditioned).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include <ceres/gradient_checker.h>
#include <ceres/loss_function.h>

#include "t3tune/ident/equation_error_cost.hpp"
#include "t3tune/ident/fls_parameter_vector.hpp"
#include "t3tune/ident/fls_regularisation.hpp"
#include "t3tune/ident/gaussian_sampler.hpp"
#include "t3tune/ident/output_error_cost.hpp"
#include "t3tune/ident/variable_projection_cost.hpp"

namespace t3tune {
namespace {

struct Fixture {
  FlsModel structure;
  std::unique_ptr<FlsParameterVector> pv;
  std::vector<double> shape, cons;
};

// A 2-input x 3-MF grid with perturbed MFs and random consequents.
Fixture MakeFixture(FlsType type, std::uint64_t seed) {
  Fixture f;
  f.structure = FlsModel::MakeGrid(type, {"a", "b"}, {{-1.0, 1.0}, {-1.0, 1.0}}, {3, 3}, 1.5, 1.0);
  f.pv = std::make_unique<FlsParameterVector>(f.structure);
  f.shape.resize(static_cast<size_t>(f.pv->ShapeSize()));
  f.cons.resize(static_cast<size_t>(f.pv->ConsequentSize()));
  f.pv->FromModel(f.structure, f.shape.data(), f.cons.data());
  GaussianSampler rng(seed);
  for (double& v : f.shape) v += rng.Uniform(-0.1, 0.1);
  for (double& v : f.cons) v = rng.Uniform(-1.0, 1.0);
  return f;
}

// True when x is at least `margin` from every centre and support end of the fixture's MFs: the T3 lower
// membership 1 - d^0.2 has an infinite slope at its centre, and no finite difference is accurate there.
bool FarFromKinks(const FlsParameterVector& pv, const std::vector<double>& shape, const double* x, double margin) {
  FlsArrays<double> a(pv);
  std::vector<double> cons(static_cast<size_t>(pv.ConsequentSize()), 0.0);
  pv.Map(shape.data(), cons.data(), &a);
  const FlsParameters<double> p = a.View();
  for (int i = 0; i < pv.layout().NumInputs(); ++i) {
    for (int j = pv.layout().mf_offset[static_cast<size_t>(i)]; j < pv.layout().mf_offset[static_cast<size_t>(i + 1)]; ++j) {
      const double d = std::abs(x[i] - p.centres[j]);
      if (d < margin || std::abs(d - p.upper_widths[j]) < margin || std::abs(d - p.lower_widths[j]) < margin) return false;
    }
  }
  return true;
}

// Largest |automatic - numeric| entry of each Jacobian block relative to the block's largest entry (a per-entry
// relative error is dominated by finite-difference noise on entries near 0), maximised over the blocks.
double MaxRelativeError(const ceres::CostFunction& cost, std::vector<double*> blocks) {
  ceres::NumericDiffOptions nd;
  // The checker uses Ridders' extrapolation; its default first step (1e-2 relative) crosses the MF support
  // kinks of nearby samples, so start small.
  nd.ridders_relative_initial_step_size = 1e-5;
  const std::vector<const ceres::Manifold*>* euclidean = nullptr;
  ceres::GradientChecker checker(&cost, euclidean, nd);
  ceres::GradientChecker::ProbeResults results;
  checker.Probe(blocks.data(), 1.0, &results);
  EXPECT_TRUE(results.return_value);
  double worst = 0.0;
  for (size_t b = 0; b < results.jacobians.size(); ++b) {
    const double scale = results.local_numeric_jacobians[b].cwiseAbs().maxCoeff();
    const double error = (results.local_jacobians[b] - results.local_numeric_jacobians[b]).cwiseAbs().maxCoeff();
    EXPECT_GT(scale, 0.0) << "block " << b;
    worst = std::max(worst, error / scale);
  }
  return worst;
}

class IdentGradient : public ::testing::TestWithParam<FlsType> {};

TEST_P(IdentGradient, EquationErrorMatchesCentralDifferences) {
  Fixture f = MakeFixture(GetParam(), 5);
  GaussianSampler rng(17);
  std::vector<double> x, y;
  while (y.size() < 30) {
    const double xs[2] = {rng.Uniform(-1.2, 1.2), rng.Uniform(-1.2, 1.2)};  // some beyond the centres: clamped
    if (!FarFromKinks(*f.pv, f.shape, xs, 0.02)) continue;
    x.insert(x.end(), xs, xs + 2);
    y.push_back(rng.Uniform(-1.0, 1.0));
  }
  for (ShapeDerivatives d : {ShapeDerivatives::kAnalytic, ShapeDerivatives::kJet}) {
    SCOPED_TRACE(ShapeDerivativesToString(d));
    EquationErrorCost plain(f.pv.get(), x.data(), y.data(), 30, nullptr, d);
    EXPECT_LT(MaxRelativeError(plain, {f.shape.data(), f.cons.data()}), 1e-7);
    ceres::HuberLoss huber(0.3);
    EquationErrorCost robust(f.pv.get(), x.data(), y.data(), 30, &huber, d);
    EXPECT_LT(MaxRelativeError(robust, {f.shape.data(), f.cons.data()}), 1e-7);
  }
}

TEST_P(IdentGradient, OutputErrorMatchesCentralDifferences) {
  // Model inputs (z3, t): z3 is the integrated state, so d/dparameters flows through RK4 and the FLS input.
  FlsModel structure = FlsModel::MakeGrid(GetParam(), {"z3", "t"}, {{-1.0, 1.0}, {0.0, 0.2}}, {3, 2}, 1.5, 1.0);
  FlsParameterVector pv(structure);
  std::vector<double> shape(static_cast<size_t>(pv.ShapeSize())), cons(static_cast<size_t>(pv.ConsequentSize()));
  pv.FromModel(structure, shape.data(), cons.data());
  GaussianSampler rng(9);
  for (double& v : shape) v += rng.Uniform(-0.05, 0.05);
  for (double& v : cons) v = rng.Uniform(-2.0, 2.0);
  std::vector<double> t, z3, z2, u1;
  double tk = 0.0;
  for (int k = 0; k < 9; ++k) {
    t.push_back(tk);
    z3.push_back(0.3 + 0.5 * tk + 0.01 * rng.Normal());
    z2.push_back(0.4 * std::sin(5.0 * tk));
    u1.push_back(std::cos(3.0 * tk));
    tk += rng.Uniform(0.015, 0.025);
  }
  OutputErrorWindow w;
  w.count = 9;
  w.t = t.data();
  w.z3 = z3.data();
  w.z2 = z2.data();
  w.u1 = u1.data();
  w.inputs = {nullptr, nullptr};
  w.input_is_time = {false, true};
  w.scale = 1.0 / (t.back() - t.front());
  w.substeps = 2;
  double state = 0.32;
  OutputErrorCost cost(&pv, w, nullptr);
  EXPECT_LT(MaxRelativeError(cost, {shape.data(), cons.data(), &state}), 1e-7);
  ceres::CauchyLoss cauchy(0.05);
  OutputErrorCost robust(&pv, w, &cauchy);
  EXPECT_LT(MaxRelativeError(robust, {shape.data(), cons.data(), &state}), 1e-7);
}

TEST_P(IdentGradient, VariableProjectionMatchesCentralDifferencesAtZeroResidual) {
  Fixture f = MakeFixture(GetParam(), 23);
  const int m = f.pv->NumRules();
  for (int l = 0; l < m; ++l) {
    f.cons[static_cast<size_t>(l)] = 0.3 + 0.5 * (l / 3) - 0.8 * (l % 3);
    if (!f.pv->Tied()) f.cons[static_cast<size_t>(m + l)] = f.cons[static_cast<size_t>(l)];
  }
  // Data produced by the model itself: at this shape the projected residual is 0.
  FlsArrays<double> a(*f.pv);
  f.pv->Map(f.shape.data(), f.cons.data(), &a);
  FlsWorkspace<double> ws(f.pv->layout());
  GaussianSampler rng(31);
  std::vector<double> x, y;
  while (y.size() < 200) {
    const double xs[2] = {rng.Uniform(-1.0, 1.0), rng.Uniform(-1.0, 1.0)};
    if (!FarFromKinks(*f.pv, f.shape, xs, 0.02)) continue;
    x.insert(x.end(), xs, xs + 2);
    y.push_back(EvaluateFls(f.pv->layout(), a.View(), xs, &ws));
  }
  FlsRegularisation reg;
  reg.ridge = 0.0;
  const LinearPrior prior = ConsequentPrior(*f.pv, reg, 200);
  for (ShapeDerivatives d : {ShapeDerivatives::kAnalytic, ShapeDerivatives::kJet}) {
    SCOPED_TRACE(ShapeDerivativesToString(d));
    VariableProjectionCost cost(f.pv.get(), x.data(), y.data(), 200, &prior, 1, d);
    std::vector<double> w(f.cons.size());
    ASSERT_TRUE(cost.Consequents(f.shape.data(), w.data()));
    for (size_t k = 0; k < w.size(); ++k) EXPECT_NEAR(w[k], f.cons[k], 1e-8) << k;
    EXPECT_LT(MaxRelativeError(cost, {f.shape.data()}), 1e-7);
  }
}

INSTANTIATE_TEST_SUITE_P(Types, IdentGradient, ::testing::Values(FlsType::kT1, FlsType::kT2, FlsType::kT3),
                         [](const ::testing::TestParamInfo<FlsType>& info) {
                           return std::string(FlsTypeToString(info.param));
                         });

}  // namespace
}  // namespace t3tune
