// The hold_manifold law under measurement noise, over many noise seeds (workflows/noise_evaluation.hpp; the
// tables of docs/controller.md "Result"): the preset's hand-chosen gains and the gains the tuner finds from
// tuning/hold_manifold.yaml, each beside the best oracle on the same seeds. The target — tracking RMSE
// within 10 % of the best oracle, total variation of u within 3x — is asserted on the upper end of the 95 %
// interval of the per-seed ratios, at every intensity; the documented means to their printed digits in the
// documented build only (documented_build.hpp).
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "documented_build.hpp"
#include "t3tune/control/controller_interface.hpp"
#include "t3tune/tune/rollout_problem.hpp"
#include "t3tune/tune/tuner.hpp"
#include "t3tune/tune/tuning_spec.hpp"
#include "workflows/noise_evaluation.hpp"

namespace t3tune {
namespace {

const std::vector<double> kIntensities = {0.0, 1e-6, 1e-4};  // [unit^2 s]

struct DocumentedCell {
  double rmse, tv;
  double rmse_ratio_upper = -1.0, tv_ratio_upper = -1.0;  // upper ends of the ratios' intervals; < 0: not stated
};

void ExpectTargetMet(const NoiseRow& row, const NoiseCell& c) {
  EXPECT_EQ(c.diverged, 0);
  EXPECT_EQ(row.oracle.diverged, 0);
  EXPECT_LE(c.rmse_ratio.upper(), 1.10) << "tracking RMSE / oracle's " << c.rmse_ratio.mean;
  EXPECT_LE(c.tv_ratio.upper(), 3.0) << "TV of u / oracle's " << c.tv_ratio.mean;
}

void ExpectDocumented(const NoiseCell& c, const DocumentedCell& d, const std::string& not_documented) {
  if (!not_documented.empty()) return;
  EXPECT_NEAR(c.rmse_mean.mean, d.rmse, 0.0005);
  EXPECT_NEAR(c.tv_mean.mean, d.tv, 0.005 * d.tv);
  if (d.rmse_ratio_upper >= 0.0) EXPECT_NEAR(c.rmse_ratio.upper(), d.rmse_ratio_upper, 0.0015);
  if (d.tv_ratio_upper >= 0.0) EXPECT_NEAR(c.tv_ratio.upper(), d.tv_ratio_upper, 0.015);
}

// The preset (hand-chosen gains) and the default preset, 20 seeds per intensity.
TEST(HoldManifoldNoise, PresetWithinTenPercentOfTheOracleOverTwentySeeds) {
  const NoiseEvaluation e =
      EvaluateMeasurementNoise({{"hold_manifold", MakeControllerConfig(ControllerPreset::kHoldManifold)},
                                {"default", MakeControllerConfig(ControllerPreset::kDefault)}},
                               kIntensities, 20, 2);
  std::printf("%s", e.FormatTable().c_str());
  const std::string not_documented = testing::WhyNotTheDocumentedBuild();
  // Documented (docs/controller.md): hold_manifold, default, oracle per intensity.
  const DocumentedCell doc[3][3] = {{{0.7042, 26.9, 0.892, 1.35}, {1.0057, 26.4}, {0.7892, 19.9}},
                                    {{0.6981, 17351.1, 0.919, 0.42}, {1.0152, 30259.5}, {0.7622, 41494.2}},
                                    {{0.7692, 109167.9, 1.014, 1.01}, {1.1567, 101895.0}, {0.7674, 108085.9}}};
  ASSERT_EQ(e.rows.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    SCOPED_TRACE(e.rows[i].intensity);
    const NoiseRow& row = e.rows[i];
    ExpectTargetMet(row, row.controllers[0]);
    // The default aims at e = 0: 25-50 % above the oracle, significantly.
    EXPECT_GT(row.controllers[1].rmse_ratio.lower(), 1.2);
    ExpectDocumented(row.controllers[0], doc[i][0], not_documented);
    ExpectDocumented(row.controllers[1], doc[i][1], not_documented);
    ExpectDocumented(row.oracle, doc[i][2], not_documented);
  }
  if (!not_documented.empty()) std::printf("documented digits not checked: %s\n", not_documented.c_str());
}

// tuning/hold_manifold.yaml as committed (its budget, seed and scenarios, which include measurement noise up to
// 1e-4) run by the tuner from the gain table's values; the best point evaluated on 10 other seeds per intensity.
TEST(HoldManifoldNoise, TunerFromTheSpecReachesTheTarget) {
  TuningSpec spec = ReadTuningSpec(std::string(T3TUNE_SOURCE_DIR) + "/tuning/hold_manifold.yaml");
  spec.options.num_threads = 2;
  RolloutProblem problem(spec);
  TuneSummary tune;
  Tune(spec.options, &problem, &tune);
  const ControllerConfig tuned = problem.ControllerAt(tune.best.x, 0);
  const ControllerConfig start = problem.ControllerAt(tune.initial.x, 0);
  std::printf("cost %.6f -> %.6f in %d evaluations;", tune.initial_cost(), tune.best_cost(), tune.evaluations);
  for (size_t i = 0; i < spec.variables.size(); ++i) {
    std::printf(" %s = %.6g", spec.variables[i].variable.name.c_str(), tune.best.x[i]);
  }
  std::printf("\n");
  EXPECT_LT(tune.best_cost(), 0.9 * tune.initial_cost());
  const NoiseEvaluation e = EvaluateMeasurementNoise({{"tuned", tuned}, {"start", start}}, kIntensities, 10, 2);
  std::printf("%s", e.FormatTable().c_str());
  const std::string not_documented = testing::WhyNotTheDocumentedBuild();
  const DocumentedCell doc[3] = {{0.6904, 38.8, 0.875, 1.95}, {0.6883, 6197.1, 0.909, 0.15},
                                 {0.7089, 120501.6, 0.961, 1.12}};
  for (size_t i = 0; i < 3; ++i) {
    SCOPED_TRACE(e.rows[i].intensity);
    ExpectTargetMet(e.rows[i], e.rows[i].controllers[0]);
    ExpectDocumented(e.rows[i].controllers[0], doc[i], not_documented);
  }
  // Where the tuner started (the gain table's values) misses the target at the paper's largest reading: some
  // of its runs diverge.
  EXPECT_GT(e.rows[2].controllers[1].diverged, 0);
  ExpectDocumented(e.rows[0].controllers[1], {0.8266, 41.3}, not_documented);
  ExpectDocumented(e.rows[1].controllers[1], {0.8404, 10936.6}, not_documented);
  if (not_documented.empty()) {
    // docs/controller.md: the cost at the start and at the end, and the tuned gains to their printed digits.
    EXPECT_NEAR(tune.initial_cost(), 79.34, 0.005);
    EXPECT_NEAR(tune.best_cost(), 0.6849, 0.00005);
    const double documented[9] = {0.640, 2.772, 3.973, 19.20, 0.0688, 0.984, 1.836, 1.198, 1.389};
    ASSERT_EQ(spec.variables.size(), 9u);
    for (size_t i = 0; i < 9; ++i) EXPECT_NEAR(tune.best.x[i], documented[i], 5e-4 * documented[i] + 5e-4);
  }
  EXPECT_GT(e.rows[2].controllers[1].rmse_mean.mean, 1.1 * e.rows[2].oracle.rmse_mean.mean);
}

// The default's design choice of the model sigma1' (docs/controller.md, reason (iv)): under measurement noise of
// per-sample variance 0.05 (r = 5e-5 unit^2 s), the filtered difference of the measured sigma1 against the model
// sigma1' and against the compensator off, 20 seeds.
TEST(HoldManifoldNoise, DefaultsModelSigmaDotUnderNoiseOverTwentySeeds) {
  ControllerConfig model = MakeControllerConfig(ControllerPreset::kDefault);
  ControllerConfig filtered = model, off = model;
  filtered.sigma_dot_source = SigmaDotSource::kFiltered;
  off.parts.compensator = false;
  const NoiseEvaluation e =
      EvaluateMeasurementNoise({{"model", model}, {"filtered", filtered}, {"off", off}}, {5e-5}, 20, 2);
  std::printf("%s", e.FormatTable().c_str());
  const NoiseRow& row = e.rows[0];
  // The model sigma1' is better than the filtered one, the compensator off better still (intervals apart).
  EXPECT_LT(row.controllers[0].rmse_mean.upper(), row.controllers[1].rmse_mean.lower());
  EXPECT_LT(row.controllers[2].rmse_mean.upper(), row.controllers[0].rmse_mean.lower());
  const std::string not_documented = testing::WhyNotTheDocumentedBuild();
  ExpectDocumented(row.controllers[0], {1.0929, 82596.1}, not_documented);
  ExpectDocumented(row.controllers[1], {2.3686, 84223.6}, not_documented);
  ExpectDocumented(row.controllers[2], {1.0502, 81526.2}, not_documented);
}

}  // namespace
}  // namespace t3tune
