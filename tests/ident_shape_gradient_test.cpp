// FlsShapeGradient (the hand-derived shape Jacobian) against two independent computations: ceres::Jet
// seeded on EVERY shape parameter through FlsParameterVector::Map and the generic EvaluateFls (exact to
// rounding, at any point: clamped inputs, inputs exactly at a centre, inputs with no lower-active MF), and
// central differences of the double evaluator away from the membership kinks. T1, T2, T3 (default and a
// single custom slice), 2 and 3 inputs, narrow lower supports.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include <ceres/jet.h>

#include "t3tune/fuzzy/fls_evaluator.hpp"
#include "t3tune/ident/fls_parameter_vector.hpp"
#include "t3tune/ident/fls_shape_gradient.hpp"
#include "t3tune/ident/gaussian_sampler.hpp"

namespace t3tune {
namespace {

constexpr int kLanes = 32;  // >= every case's ShapeSize
using Jet = ceres::Jet<double, kLanes>;

struct Case {
  std::string name;
  FlsType type;
  int inputs;
  double lower_factor;          // initial wl / spacing (upper 1.5)
  std::vector<FlsSlice> slices;  // empty: the type's defaults
};

struct Model {
  FlsModel structure;
  std::vector<double> shape, cons;
};

Model MakeModel(const Case& c, std::uint64_t seed) {
  std::vector<std::string> names;
  std::vector<std::array<double, 2>> ranges;
  for (int i = 0; i < c.inputs; ++i) {
    names.push_back("x" + std::to_string(i));
    ranges.push_back({-1.0, 1.0});
  }
  Model m;
  m.structure = FlsModel::MakeGrid(c.type, names, ranges, std::vector<int>(static_cast<size_t>(c.inputs), 3), 1.5,
                                   c.type == FlsType::kT1 ? 1.5 : c.lower_factor);
  if (!c.slices.empty()) m.structure.slices = c.slices;
  FlsParameterVector pv(m.structure);
  m.shape.resize(static_cast<size_t>(pv.ShapeSize()));
  m.cons.resize(static_cast<size_t>(pv.ConsequentSize()));
  pv.FromModel(m.structure, m.shape.data(), m.cons.data());
  GaussianSampler rng(seed);
  for (double& v : m.shape) v += rng.Uniform(-0.15, 0.15);
  for (double& v : m.cons) v = rng.Uniform(-2.0, 2.0);  // wbar != wlow
  return m;
}

// dy/dshape by Jets seeded on every shape entry; y through the same generic kernel.
double JetGradient(const FlsParameterVector& pv, const Model& m, const double* x, std::vector<double>* grad) {
  std::vector<Jet> shape(m.shape.size()), cons(m.cons.size()), xj(static_cast<size_t>(pv.layout().NumInputs()));
  for (size_t k = 0; k < shape.size(); ++k) shape[k] = Jet(m.shape[k], static_cast<int>(k));
  for (size_t k = 0; k < cons.size(); ++k) cons[k] = Jet(m.cons[k]);
  for (size_t i = 0; i < xj.size(); ++i) xj[i] = Jet(x[i]);
  FlsArrays<Jet> a(pv);
  pv.Map(shape.data(), cons.data(), &a);
  FlsWorkspace<Jet> ws(pv.layout());
  const Jet y = EvaluateFls(pv.layout(), a.View(), xj.data(), &ws);
  grad->assign(shape.size(), 0.0);
  for (size_t k = 0; k < shape.size(); ++k) (*grad)[k] = y.v[static_cast<int>(k)];
  return y.a;
}

double EvaluateDouble(const FlsParameterVector& pv, const std::vector<double>& shape, const std::vector<double>& cons,
                      const double* x) {
  FlsArrays<double> a(pv);
  pv.Map(shape.data(), cons.data(), &a);
  FlsWorkspace<double> ws(pv.layout());
  return EvaluateFls(pv.layout(), a.View(), x, &ws);
}

// Points: random in [-1.3, 1.3]^n (so some inputs are clamped to the outermost centre), and the same with
// one coordinate moved exactly onto a centre.
std::vector<std::vector<double>> Points(const FlsParameterVector& pv, const Model& m, int count, std::uint64_t seed) {
  GaussianSampler rng(seed);
  const int n = pv.layout().NumInputs();
  std::vector<std::vector<double>> pts;
  for (int k = 0; k < count; ++k) {
    std::vector<double> x(static_cast<size_t>(n));
    for (double& v : x) v = rng.Uniform(-1.3, 1.3);
    pts.push_back(x);
    const int i = rng.UniformInt(0, n - 1);
    const int mf = pv.layout().mf_offset[static_cast<size_t>(i)] + rng.UniformInt(0, 2);
    x[static_cast<size_t>(i)] = m.shape[static_cast<size_t>(pv.CentreIndex(mf))];
    pts.push_back(x);
  }
  return pts;
}

class IdentShapeGradient : public ::testing::TestWithParam<Case> {};

TEST_P(IdentShapeGradient, EqualsJetsAtEveryPoint) {
  const Model m = MakeModel(GetParam(), 7);
  const FlsParameterVector pv(m.structure);
  ASSERT_LE(pv.ShapeSize(), kLanes);
  FlsShapeGradient g(pv);
  g.SetParameters(m.shape.data(), m.cons.data());
  std::vector<double> row(static_cast<size_t>(pv.ShapeSize())), jet;
  std::vector<int> ids;
  int clamped = 0, nonzero_rows = 0;
  for (const std::vector<double>& x : Points(pv, m, 300, 11)) {
    std::fill(row.begin(), row.end(), 1e300);  // entries not in ids must be left alone
    const double y = g.Compute(x.data(), row.data(), &ids);
    const double y_jet = JetGradient(pv, m, x.data(), &jet);
    EXPECT_NEAR(y, y_jet, 1e-13 * (1.0 + std::abs(y_jet)));
    double scale = 0.0;
    for (double v : jet) scale = std::max(scale, std::abs(v));
    nonzero_rows += scale > 0.0;
    for (int k = 0; k < pv.ShapeSize(); ++k) {
      const bool listed = std::find(ids.begin(), ids.end(), k) != ids.end();
      if (listed) {
        EXPECT_NEAR(row[static_cast<size_t>(k)], jet[static_cast<size_t>(k)], 1e-12 * (1.0 + scale)) << "entry " << k;
      } else {
        EXPECT_EQ(jet[static_cast<size_t>(k)], 0.0) << "entry " << k << " is touched but not listed";
        EXPECT_EQ(row[static_cast<size_t>(k)], 1e300);
      }
    }
    for (double v : x) clamped += std::abs(v) > 1.15;
  }
  EXPECT_GT(clamped, 50);  // the clamp's chain term was exercised
  EXPECT_GT(nonzero_rows, 500);
}

TEST_P(IdentShapeGradient, MatchesCentralDifferencesAwayFromKinks) {
  const Model m = MakeModel(GetParam(), 13);
  const FlsParameterVector pv(m.structure);
  FlsShapeGradient g(pv);
  g.SetParameters(m.shape.data(), m.cons.data());
  FlsArrays<double> a(pv);
  pv.Map(m.shape.data(), m.cons.data(), &a);
  const FlsParameters<double> p = a.View();
  const int n = pv.layout().NumInputs();
  const double h = 1e-6;
  std::vector<double> row(static_cast<size_t>(pv.ShapeSize()), 0.0);
  std::vector<int> ids;
  int checked = 0;
  for (const std::vector<double>& x : Points(pv, m, 200, 19)) {
    // Central differences are meaningless within h of a centre, a support end or a clamp boundary.
    bool far = true;
    for (int i = 0; i < n; ++i) {
      const int begin = pv.layout().mf_offset[static_cast<size_t>(i)];
      const int end = pv.layout().mf_offset[static_cast<size_t>(i + 1)];
      for (int j = begin; j < end; ++j) {
        const double d = std::abs(x[static_cast<size_t>(i)] - p.centres[j]);
        far = far && d > 0.02 && std::abs(d - p.upper_widths[j]) > 0.02 && std::abs(d - p.lower_widths[j]) > 0.02;
      }
    }
    if (!far) continue;
    std::fill(row.begin(), row.end(), 0.0);
    g.Compute(x.data(), row.data(), &ids);
    double scale = 0.0;
    std::vector<double> fd(row.size());
    for (size_t k = 0; k < row.size(); ++k) {
      std::vector<double> plus = m.shape, minus = m.shape;
      plus[k] += h;
      minus[k] -= h;
      fd[k] = (EvaluateDouble(pv, plus, m.cons, x.data()) - EvaluateDouble(pv, minus, m.cons, x.data())) / (2.0 * h);
      scale = std::max(scale, std::abs(fd[k]));
    }
    for (size_t k = 0; k < row.size(); ++k) EXPECT_NEAR(row[k], fd[k], 1e-6 * (1.0 + scale)) << "entry " << k;
    ++checked;
  }
  EXPECT_GT(checked, 20);
}

TEST(IdentShapeGradientEdges, NanInputAndEmptySupport) {
  const Model m = MakeModel({"t3", FlsType::kT3, 2, 1.0, {}}, 3);
  const FlsParameterVector pv(m.structure);
  FlsShapeGradient g(pv);
  g.SetParameters(m.shape.data(), m.cons.data());
  std::vector<double> row(static_cast<size_t>(pv.ShapeSize()), 5.0);
  std::vector<int> ids;
  const double nan_x[2] = {std::nan(""), 0.1};
  EXPECT_TRUE(std::isnan(g.Compute(nan_x, row.data(), &ids)));
  EXPECT_TRUE(ids.empty());
  // Narrow upper widths: the middle of a gap between two centres has no active MF (zero denominator).
  Model narrow = m;
  for (int j = 0; j < pv.NumMfs(); ++j) narrow.shape[static_cast<size_t>(pv.LogWidthIndex(j))] = std::log(0.2);
  FlsShapeGradient gn(pv);
  gn.SetParameters(narrow.shape.data(), narrow.cons.data());
  const double gap[2] = {0.5 * (narrow.shape[0] + narrow.shape[1]), narrow.shape[3]};
  EXPECT_EQ(gn.Compute(gap, row.data(), &ids), 0.0);
  EXPECT_FALSE(ids.empty());  // input 1 sits on a centre: its MF is listed, with zero derivatives
  for (int id : ids) EXPECT_EQ(row[static_cast<size_t>(id)], 0.0);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, IdentShapeGradient,
    ::testing::Values(Case{"t1", FlsType::kT1, 2, 1.5, {}}, Case{"t2", FlsType::kT2, 2, 1.0, {}},
                      Case{"t3", FlsType::kT3, 2, 1.0, {}}, Case{"t3_narrow_lower", FlsType::kT3, 2, 0.4, {}},
                      Case{"t3_one_slice", FlsType::kT3, 2, 0.8, {FlsSlice{0.3, 0.9}}},
                      Case{"t2_three_inputs", FlsType::kT2, 3, 0.5, {}},
                      Case{"t3_three_inputs", FlsType::kT3, 3, 0.7, {}}),
    [](const ::testing::TestParamInfo<Case>& info) { return info.param.name; });

}  // namespace
}  // namespace t3tune
