// Baselines printed beside every FLS fit, so a user sees whether the fuzzy model is worth it:
// - the mean predictor: y = mean of the training targets;
// - a polynomial of total degree <= `degree` in the (standardised) inputs, linear in its coefficients,
//   fitted by ridge least squares on the training samples (Eigen):
//     min_c |Phi c - y|^2 + ridge * N * |c without the constant term|^2
//   with Phi the monomials of x_std = (x - mean) / std (mean and std of the training samples).
//
//   PolynomialBaseline p = FitPolynomialBaseline(data, 3, 1e-6);   // 35 terms for 4 inputs
//   double y = p.Evaluate(x);
#pragma once

#include <vector>

#include "t3tune/ident/ident_data.hpp"

namespace t3tune {

struct PolynomialBaseline {
  int degree = 0;
  std::vector<std::vector<int>> exponents;  // one multi-index per term (the constant first)
  std::vector<double> coefficients;
  std::vector<double> mean, scale;          // input standardisation
  int NumTerms() const { return static_cast<int>(exponents.size()); }
  double Evaluate(const double* x) const;
};

// Fitted on the samples of `data` not marked validation. degree >= 0, ridge >= 0. Throws
// std::invalid_argument on misuse or when there are no training samples.
PolynomialBaseline FitPolynomialBaseline(const IdentData& data, int degree, double ridge);

// Mean of y over the training samples.
double MeanBaseline(const IdentData& data);

}  // namespace t3tune
