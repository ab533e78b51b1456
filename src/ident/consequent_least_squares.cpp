#include "t3tune/ident/consequent_least_squares.hpp"

#include <vector>

#include <Eigen/Dense>

namespace t3tune {

bool FitConsequents(const FlsParameterVector& pv, const double* shape, const double* x, const double* y, int count,
                    const LinearPrior& prior, double* consequents) {
  const int p = pv.ConsequentSize(), m = pv.ConsequentsPerSide(), n = pv.layout().NumInputs();
  Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(p, p);  // column-major; symmetric so either order works
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(p);
  FlsArrays<double> arrays(pv);
  std::vector<double> zero(static_cast<size_t>(pv.ConsequentSize()), 0.0);
  pv.Map(shape, zero.data(), &arrays);
  FlsWorkspace<double> ws(pv.layout());
  FlsRegressor<double> reg(pv.layout());
  std::vector<int> idx;
  std::vector<double> val;
  for (int i = 0; i < count; ++i) {
    EvaluateFls(pv.layout(), arrays.View(), x + static_cast<size_t>(i) * n, &ws, &reg);
    idx.clear();
    val.clear();
    for (int l = 0; l < m; ++l) {
      if (pv.Tied()) {
        const double v = reg.upper[l] + reg.lower[l];
        if (v != 0.0) {
          idx.push_back(l);
          val.push_back(v);
        }
      } else {
        if (reg.upper[l] != 0.0) {
          idx.push_back(l);
          val.push_back(reg.upper[l]);
        }
        if (reg.lower[l] != 0.0) {
          idx.push_back(m + l);
          val.push_back(reg.lower[l]);
        }
      }
    }
    for (size_t a = 0; a < idx.size(); ++a) {
      rhs[idx[a]] += val[a] * y[i];
      for (size_t b = 0; b < idx.size(); ++b) normal(idx[a], idx[b]) += val[a] * val[b];
    }
  }
  prior.AccumulateNormal(normal.data(), rhs.data());
  Eigen::LLT<Eigen::MatrixXd> llt(normal);
  if (llt.info() != Eigen::Success) return false;
  const Eigen::VectorXd w = llt.solve(rhs);
  if (!w.allFinite()) return false;
  for (int k = 0; k < p; ++k) consequents[k] = w[k];
  return true;
}

}  // namespace t3tune
