// The metrics (docs/definitions.md, "Metrics"), defined once and used by the simulator, the tuner, the reports and tests.
//
// On the uniform output grid t_k = k Ts, k = 0..N (N Ts = T), with the inputs u_k held over [t_k, t_{k+1}),
// k = 0..N-1, and |x| the Euclidean norm everywhere:
//   tracking_rmse     sqrt(mean_k |e_k|^2)                       (true error, not the measured one)
//   estimation_rmse   sqrt(mean_k (Fhat_k - truth_k)^2)          truth = F(z) - F(zd) + d (docs/definitions.md, "Plant and reference")
//   energy            integral |u|^2 dt = sum_k |u_k|^2 Ts        (exact for held inputs)
//   peak_u            max_k |u_k|
//   saturated_fraction  share of control periods in which some input was clipped
//   total_variation   sum_k |u_{k+1} - u_k|                       (chattering)
//   final_error       |e_N|
// A diverged rollout stops at the last finite sample; its metrics cover the samples before that, so they
// are always finite. The tuning cost puts any diverged rollout above every finite cost.
//
//   MetricsAccumulator acc(ts);
//   acc.AddSample(e, fhat, truth);  acc.AddInput(u, saturated);  ...   RolloutMetrics m = acc.Finish();
#pragma once

#include <string>

namespace t3tune {

struct RolloutMetrics {
  double tracking_rmse = 0.0;
  double estimation_rmse = 0.0;
  double energy = 0.0;
  double peak_u = 0.0;
  double saturated_fraction = 0.0;
  double total_variation = 0.0;
  double final_error = 0.0;
  long samples = 0;  // grid points covered
};

class MetricsAccumulator {
 public:
  explicit MetricsAccumulator(double ts) : ts_(ts) {}
  void Reset();
  // One output-grid point: the true error, the controller's estimate and the quantity it estimates.
  void AddSample(const double* e, double fhat, double truth);
  // One control period: the applied input and whether it was clipped.
  void AddInput(const double* u, bool saturated);
  RolloutMetrics Finish() const;

 private:
  double ts_;
  long samples_ = 0, inputs_ = 0, saturated_ = 0;
  double sum_e2_ = 0.0, sum_est2_ = 0.0, energy_ = 0.0, peak_ = 0.0, tv_ = 0.0, last_e_ = 0.0;
  double u_prev_[2] = {0.0, 0.0};
};

// Cost for tuning: w_rmse * RMSE + w_energy * energy + w_saturation * saturated_fraction
// + w_total_variation * total_variation + w_estimation * estimation_rmse, capped at max_finite_cost.
// A diverged rollout costs DivergedCost(max_finite_cost, t_diverged / T), in [1.5, 2] x max_finite_cost: above
// any finite cost (finite costs are capped at max_finite_cost), and worse the earlier it failed (so an
// optimiser still sees a slope).
struct CostWeights {
  double w_rmse = 1.0;
  double w_energy = 0.0;
  double w_saturation = 0.0;
  double w_total_variation = 0.0;
  double w_estimation = 0.0;
  double max_finite_cost = 1e6;
};

// The one rule for pricing divergence (the simulator's RolloutCost and the tuner's PenalizedScenarioCost):
// penalty * (2 - 0.5 * progress), progress = share of the horizon survived, clamped to [0, 1] (NaN -> 0).
double DivergedCost(double penalty, double progress);

double RolloutCost(const RolloutMetrics& m, bool diverged, double diverged_time, double t_final,
                   const CostWeights& w);

}  // namespace t3tune
