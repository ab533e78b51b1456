// Evaluates a T1 model through the installed library; exit 0 only for the known value.
#include <cmath>
#include <cstdio>

#include "t3tune/fuzzy/fls_evaluator.hpp"

int main() {
  t3tune::FlsModel m = t3tune::FlsModel::MakeGrid(t3tune::FlsType::kT1, {"x"}, {{0.0, 1.0}}, {2}, 1.0, 1.0);
  m.upper_rules = m.lower_rules = {2.0, 4.0};
  t3tune::FlsEvaluator eval(m);
  const double x = 0.25;
  const double y = eval.Evaluate(&x);  // 0.75 * 2 + 0.25 * 4
  std::printf("y = %.17g\n", y);
  return std::fabs(y - 2.5) < 1e-15 ? 0 : 1;
}
