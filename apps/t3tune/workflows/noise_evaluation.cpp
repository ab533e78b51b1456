#include "workflows/noise_evaluation.hpp"

#include <cstdint>
#include <cstdio>

#include "t3tune/sim/rollout.hpp"
#include "workflows/oracle_benchmark.hpp"

#ifdef T3TUNE_WITH_OPENMP
#include <omp.h>
#endif

namespace t3tune {
namespace {

void Summarise(NoiseCell* c, const NoiseCell* oracle) {
  c->rmse_mean = MeanWithInterval(c->rmse);
  c->tv_mean = MeanWithInterval(c->tv);
  if (oracle == nullptr) return;
  std::vector<double> rr, tr;
  for (size_t k = 0; k < c->rmse.size(); ++k) {
    rr.push_back(c->rmse[k] / oracle->rmse[k]);
    tr.push_back(c->tv[k] / oracle->tv[k]);
  }
  c->rmse_ratio = MeanWithInterval(rr);
  c->tv_ratio = MeanWithInterval(tr);
}

}  // namespace

NoiseEvaluation EvaluateMeasurementNoise(const std::vector<std::pair<std::string, ControllerConfig>>& controllers,
                                         const std::vector<double>& intensities, int seeds, int threads) {
  NoiseEvaluation e;
  e.seeds = seeds;
  for (const auto& c : controllers) e.names.push_back(c.first);
  const int n_ctrl = static_cast<int>(controllers.size()), per_seed = n_ctrl + 1;  // last: the oracle
  const int total = static_cast<int>(intensities.size()) * seeds * per_seed;
  std::vector<double> rmse(static_cast<size_t>(total)), tv(rmse.size()), saturated(rmse.size());
  std::vector<int> diverged(rmse.size());
  (void)threads;
#ifdef T3TUNE_WITH_OPENMP
#pragma omp parallel for num_threads(threads > 0 ? threads : omp_get_max_threads()) schedule(dynamic, 1)
#endif
  for (int job = 0; job < total; ++job) {
    const int row = job / (seeds * per_seed), seed = (job / per_seed) % seeds, who = job % per_seed;
    Scenario s;
    s.measurement_noise_variance = intensities[static_cast<size_t>(row)] / s.ts;
    s.measurement_seed = 2 + 7 * static_cast<std::uint64_t>(seed);
    RolloutMetrics m;
    bool div = false;
    if (who < n_ctrl) {
      const ControllerConfig& config = controllers[static_cast<size_t>(who)].second;
      RolloutWorkspace ws(config);
      const RolloutResult r = Simulate(config, s, &ws);
      m = r.metrics;
      div = r.diverged();
    } else {
      const OracleResult o = RunOracle(s, BestOracleOptions());
      m = o.metrics;
      div = o.diverged;
    }
    rmse[static_cast<size_t>(job)] = m.tracking_rmse;
    tv[static_cast<size_t>(job)] = m.total_variation;
    saturated[static_cast<size_t>(job)] = m.saturated_fraction;
    diverged[static_cast<size_t>(job)] = div ? 1 : 0;
  }
  for (size_t row = 0; row < intensities.size(); ++row) {
    NoiseRow r;
    r.intensity = intensities[row];
    r.controllers.resize(static_cast<size_t>(n_ctrl));
    for (int who = 0; who < per_seed; ++who) {
      NoiseCell& c = who < n_ctrl ? r.controllers[static_cast<size_t>(who)] : r.oracle;
      for (int seed = 0; seed < seeds; ++seed) {
        const size_t j = (row * static_cast<size_t>(seeds) + static_cast<size_t>(seed)) * per_seed + who;
        c.rmse.push_back(rmse[j]);
        c.tv.push_back(tv[j]);
        c.saturated += saturated[j] / seeds;
        c.diverged += diverged[j];
      }
    }
    Summarise(&r.oracle, nullptr);
    r.oracle.rmse_ratio.mean = r.oracle.tv_ratio.mean = 1.0;
    for (NoiseCell& c : r.controllers) Summarise(&c, &r.oracle);
    e.rows.push_back(r);
  }
  return e;
}

std::string NoiseEvaluation::FormatTable() const {
  std::string s = "| r [unit^2 s] | controller | tracking RMSE | / oracle | TV of u | / oracle | saturated |\n"
                  "|---|---|---|---|---|---|---|\n";
  char line[320];
  for (const NoiseRow& r : rows) {
    for (size_t i = 0; i <= r.controllers.size(); ++i) {
      const bool is_oracle = i == r.controllers.size();
      const NoiseCell& c = is_oracle ? r.oracle : r.controllers[i];
      std::snprintf(line, sizeof line, "| %g | %s | %.4f +- %.4f | %.3f +- %.3f | %.1f +- %.1f | %.2f +- %.2f | %.1f %%%s |\n",
                    r.intensity, is_oracle ? "best oracle" : names[i].c_str(), c.rmse_mean.mean,
                    c.rmse_mean.half_width, c.rmse_ratio.mean, c.rmse_ratio.half_width, c.tv_mean.mean,
                    c.tv_mean.half_width, c.tv_ratio.mean, c.tv_ratio.half_width, 100.0 * c.saturated,
                    c.diverged > 0 ? " (diverged runs)" : "");
      s += line;
    }
  }
  return s;
}

}  // namespace t3tune
