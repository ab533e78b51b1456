// Smoothing differentiator for irregularly sampled signals: a local polynomial least-squares fit on time
// (Savitzky-Golay generalised to non-uniform steps). For each sample t_k a polynomial of `degree` in
// (t - t_k) is fitted to the samples in a window of half-width h = half_window_steps * median step; its
// value and slope at t_k are the smoothed signal and its derivative. Near the ends of a segment the window
// is shifted (keeps its width 2h) so the edge estimates use as many samples as the interior ones.
//
//   SmoothingDifferentiatorOptions o;                // degree 2, half-window 6 median steps
//   SmoothedSignal s = SmoothDifferentiate(t, z3, n, median_step, o);
//   // s.derivative[k] ~ z3'(t_k), s.value[k] ~ z3(t_k)
//
// A polynomial of degree <= `degree` is reproduced exactly (value and slope) on any sampling. With a
// uniform step and white noise of variance s^2, the slope variance is about 3 s^2 / (step^2 * m^3 / 4)
// for m samples per window (degree 2): widening the window trades noise for bias on curved signals.
#pragma once

#include <string>
#include <vector>

namespace t3tune {

struct SmoothingDifferentiatorOptions {
  int degree = 2;                 // polynomial degree, 1..4
  double half_window_steps = 6.0; // half-width of the window in units of the median sampling step (> 0)
  bool IsValid(std::string* why) const;
};

struct SmoothedSignal {
  std::vector<double> value, derivative;
  std::vector<double> leverage;  // weight of x[k] in value[k] (the smoother's hat-matrix diagonal)
};

// t strictly increasing, n >= degree + 1 samples. Throws std::invalid_argument on misuse.
SmoothedSignal SmoothDifferentiate(const double* t, const double* x, int n, double median_step,
                                   const SmoothingDifferentiatorOptions& options);

}  // namespace t3tune
