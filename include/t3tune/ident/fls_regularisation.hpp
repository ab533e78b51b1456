// Regularisation of an FLS fit, so that rules and MFs the data barely visits stay sane. Each weight is
// relative to the mean squared error: a penalty row with weight lambda counts like lambda * N samples.
//
// - smoothing: second differences of the consequents along each input of the rule grid
//   (w[j-1] - 2 w[j] + w[j+1]); zero for consequents linear along the grid, so an unvisited rule is
//   extrapolated linearly from its neighbours instead of staying wherever the start put it;
// - interaction: mixed differences w[a,b] - w[a+1,b] - w[a,b+1] + w[a+1,b+1] over every pair of inputs;
//   zero for consequents additive over the inputs, so rules that trajectories (thin curves in input space)
//   never reach are filled in additively from their neighbours (the case-study F + d is additive);
// - tie (T2/T3): wbar - wlow, the two consequent vectors differ only where the data says so;
// - ridge: a tiny pull of every consequent to 0, which only makes the linear system definite;
// - shape: pulls centres (in units of the initial spacing), log widths and width-ratio logits to their
//   initial values.
#pragma once

#include <string>
#include <vector>

#include "t3tune/ident/fls_parameter_vector.hpp"
#include "t3tune/ident/linear_prior.hpp"

namespace t3tune {

struct FlsRegularisation {
  double smoothing = 1e-8;
  double interaction = 1e-8;
  double tie = 1e-8;
  double ridge = 1e-10;
  double shape = 1e-8;
  bool IsValid(std::string* why) const;  // all finite and >= 0
};

// Rows on the consequent block.
LinearPrior ConsequentPrior(const FlsParameterVector& pv, const FlsRegularisation& reg, int num_samples);
// Rows on the shape block, centred at `initial_shape`; spacing[mf] scales the centre rows.
LinearPrior ShapePrior(const FlsParameterVector& pv, const double* initial_shape, const std::vector<double>& spacing,
                       const FlsRegularisation& reg, int num_samples);

}  // namespace t3tune
