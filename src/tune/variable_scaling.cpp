#include "t3tune/tune/variable_scaling.hpp"

#include <algorithm>
#include <cmath>

#include "t3tune/core/atomic_file.hpp"

namespace t3tune {

bool IsValidVariable(const TuningVariable& v, std::string* why) {
  const std::string who = "variable '" + v.name + "': ";
  if (v.name.empty()) {
    *why = "variable with an empty name";
    return false;
  }
  if (!std::isfinite(v.lower) || !std::isfinite(v.upper) || !std::isfinite(v.initial)) {
    *why = who + "bounds and initial value must be finite";
    return false;
  }
  if (!(v.lower < v.upper)) {
    *why = who + "lower = " + FormatDouble(v.lower) + " >= upper = " + FormatDouble(v.upper);
    return false;
  }
  if (v.initial < v.lower || v.initial > v.upper) {
    *why = who + "initial = " + FormatDouble(v.initial) + " outside [" + FormatDouble(v.lower) + ", " +
           FormatDouble(v.upper) + "]";
    return false;
  }
  if (v.log_scale && !(v.lower > 0.0)) {
    *why = who + "log scale needs lower > 0, got " + FormatDouble(v.lower);
    return false;
  }
  return true;
}

double ToUnit(const TuningVariable& v, double x) {
  const double u = v.log_scale ? (std::log(x) - std::log(v.lower)) / (std::log(v.upper) - std::log(v.lower))
                               : (x - v.lower) / (v.upper - v.lower);
  return std::clamp(u, 0.0, 1.0);
}

double FromUnit(const TuningVariable& v, double u) {
  if (u <= 0.0) return v.lower;  // the bounds exactly, not exp(log(bound))
  if (u >= 1.0) return v.upper;
  const double x = v.log_scale ? std::exp(std::log(v.lower) + u * (std::log(v.upper) - std::log(v.lower)))
                               : v.lower + u * (v.upper - v.lower);
  return std::clamp(x, v.lower, v.upper);
}

std::vector<double> ToVariables(const std::vector<TuningVariable>& vars, const std::vector<double>& u) {
  std::vector<double> x(vars.size());
  for (size_t i = 0; i < vars.size(); ++i) x[i] = FromUnit(vars[i], u[i]);
  return x;
}

std::vector<double> ToUnits(const std::vector<TuningVariable>& vars, const std::vector<double>& x) {
  std::vector<double> u(vars.size());
  for (size_t i = 0; i < vars.size(); ++i) u[i] = ToUnit(vars[i], x[i]);
  return u;
}

}  // namespace t3tune
