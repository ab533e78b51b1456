// Shared by the identification tests.
#pragma once

#include <cmath>

#include "t3tune/fuzzy/fls_evaluator.hpp"
#include "t3tune/ident/ident_data.hpp"

namespace t3tune {
namespace ident_test {

// RMSE of the model against F_true over every sample of `fresh`.
inline double TruthRmse(const FlsModel& m, const IdentData& fresh) {
  FlsEvaluator eval(m);
  double sum = 0.0;
  for (int k = 0; k < fresh.NumSamples(); ++k) {
    const double e =
        eval.Evaluate(&fresh.x[static_cast<size_t>(k * fresh.NumInputs())]) - fresh.truth[static_cast<size_t>(k)];
    sum += e * e;
  }
  return std::sqrt(sum / fresh.NumSamples());
}

}  // namespace ident_test
}  // namespace t3tune
