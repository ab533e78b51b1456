// The map between a decision variable's own unit and the normalised coordinate u in [0, 1] the optimiser
// moves in, so a step of 0.1 means "a tenth of the range" for every variable, and a tenth of the decades for a
// log-scale one. ToVariables clamps to the bounds, so exp/log rounding never leaves [lower, upper].
#pragma once

#include <string>
#include <vector>

#include "t3tune/tune/tuning_problem.hpp"

namespace t3tune {

// Checks one variable: finite bounds, lower < upper, initial inside, lower > 0 for log scale. On failure writes
// e.g. "variable 'eta': lower = 2 >= upper = 1" to *why.
bool IsValidVariable(const TuningVariable& v, std::string* why);

double ToUnit(const TuningVariable& v, double x);
double FromUnit(const TuningVariable& v, double u);
std::vector<double> ToVariables(const std::vector<TuningVariable>& vars, const std::vector<double>& u);
std::vector<double> ToUnits(const std::vector<TuningVariable>& vars, const std::vector<double>& x);

}  // namespace t3tune
