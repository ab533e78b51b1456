#include "t3tune/sim/metrics.hpp"

#include <algorithm>
#include <cmath>

namespace t3tune {

void MetricsAccumulator::Reset() {
  samples_ = inputs_ = saturated_ = 0;
  sum_e2_ = sum_est2_ = energy_ = peak_ = tv_ = last_e_ = 0.0;
  u_prev_[0] = u_prev_[1] = 0.0;
}

void MetricsAccumulator::AddSample(const double* e, double fhat, double truth) {
  const double e2 = e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
  sum_e2_ += e2;
  sum_est2_ += (fhat - truth) * (fhat - truth);
  last_e_ = std::sqrt(e2);
  ++samples_;
}

void MetricsAccumulator::AddInput(const double* u, bool saturated) {
  const double u2 = u[0] * u[0] + u[1] * u[1];
  energy_ += u2 * ts_;
  peak_ = std::max(peak_, std::sqrt(u2));
  if (inputs_ > 0) tv_ += std::hypot(u[0] - u_prev_[0], u[1] - u_prev_[1]);
  u_prev_[0] = u[0];
  u_prev_[1] = u[1];
  if (saturated) ++saturated_;
  ++inputs_;
}

RolloutMetrics MetricsAccumulator::Finish() const {
  RolloutMetrics m;
  m.samples = samples_;
  if (samples_ > 0) {
    m.tracking_rmse = std::sqrt(sum_e2_ / static_cast<double>(samples_));
    m.estimation_rmse = std::sqrt(sum_est2_ / static_cast<double>(samples_));
    m.final_error = last_e_;
  }
  m.energy = energy_;
  m.peak_u = peak_;
  m.total_variation = tv_;
  m.saturated_fraction = inputs_ > 0 ? static_cast<double>(saturated_) / static_cast<double>(inputs_) : 0.0;
  return m;
}

double DivergedCost(double penalty, double progress) {
  const double p = std::isnan(progress) ? 0.0 : std::min(std::max(progress, 0.0), 1.0);
  return penalty * (2.0 - 0.5 * p);
}

double RolloutCost(const RolloutMetrics& m, bool diverged, double diverged_time, double t_final,
                   const CostWeights& w) {
  if (diverged) return DivergedCost(w.max_finite_cost, t_final > 0.0 ? diverged_time / t_final : 0.0);
  const double c = w.w_rmse * m.tracking_rmse + w.w_energy * m.energy + w.w_saturation * m.saturated_fraction +
                   w.w_total_variation * m.total_variation + w.w_estimation * m.estimation_rmse;
  if (!std::isfinite(c)) return w.max_finite_cost;
  return std::min(c, w.max_finite_cost);
}

}  // namespace t3tune
