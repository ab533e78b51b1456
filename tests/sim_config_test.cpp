#include <gtest/gtest.h>

#include <string>

#include "t3tune/core/input_error.hpp"
#include "t3tune/dynamics/builtin_plant.hpp"
#include "t3tune/io/sim_config.hpp"

namespace t3tune {
namespace {

const std::string kDir = std::string(T3TUNE_TEST_DATA_DIR) + "/configs";

std::string ErrorOf(const std::string& yaml) {
  try {
    ParseSimConfig(yaml, "c.yaml", "");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SimConfig, EmptyIsTheCaseStudyWithTheDefaultPreset) {
  const SimConfig c = ParseSimConfig("", "c.yaml", "");
  EXPECT_EQ(c.scenario.t_final, 10.0);
  EXPECT_EQ(c.scenario.initial_error[2], 1.0);
  EXPECT_EQ(c.controller.preset, ControllerPreset::kDefault);
  EXPECT_EQ(c.controller.ts, c.scenario.ts);
  EXPECT_TRUE(c.controller.gains == ControllerGains());
}

TEST(SimConfig, ReadsEveryKey) {
  const SimConfig c = ReadSimConfig(kDir + "/full.yaml");
  const Scenario& s = c.scenario;
  EXPECT_EQ(s.initial_error[1], -0.25);
  const auto* plant = dynamic_cast<const BuiltinPlant*>(s.plant.get());
  ASSERT_NE(plant, nullptr);
  EXPECT_EQ(plant->plant().function, PlantFunction::kMild);
  EXPECT_EQ(plant->plant().disturbance, Disturbance::kZero);
  EXPECT_EQ(s.process_noise_variance, 0.05);
  EXPECT_EQ(s.process_seed, 3u);
  EXPECT_EQ(s.measurement_seed, 4u);
  EXPECT_EQ(s.ts, 0.002);
  EXPECT_EQ(s.integrator, Integrator::kCvode);
  EXPECT_EQ(s.cvode_rtol, 1e-9);
  EXPECT_EQ(s.divergence_bound, 500.0);
  const ControllerConfig& k = c.controller;
  EXPECT_EQ(k.preset, ControllerPreset::kPaper);
  EXPECT_FALSE(k.parts.compensator);
  EXPECT_FALSE(k.parts.adaptation);
  EXPECT_EQ(k.optimal_inputs, OptimalInputs::kBoth);
  EXPECT_EQ(k.compensator_channel, CompensatorChannel::kU1);
  EXPECT_EQ(k.sigma_dot_source, SigmaDotSource::kFiltered);
  EXPECT_EQ(k.adaptation_signal, AdaptationSignal::kTrackingError);
  EXPECT_EQ(k.estimator.model.type, FlsType::kT2);
  EXPECT_EQ(k.u_max, 20.0);
  EXPECT_EQ(k.gains[GainId::kEta], 0.5);
  EXPECT_EQ(k.gains[GainId::kL33], 2.0);
  EXPECT_EQ(k.gains[GainId::kEps], 0.001);  // the paper preset's value where the file says nothing
  EXPECT_EQ(k.ts, 0.002);
  const ControllerPreset def = ControllerPreset::kDefault;
  EXPECT_EQ(ReadSimConfig(kDir + "/full.yaml", &def).controller.preset, ControllerPreset::kDefault);
}

TEST(SimConfig, ErrorsNameTheFileAndKey) {
  EXPECT_EQ(ErrorOf("scenario: {t_final: 1, integrater: rk4}"),
            "c.yaml:1: scenario.integrater: unknown key (allowed: actuator_time_constant, cvode, disturbance, "
            "divergence_bound, dt, initial_error, initial_pose, initial_state, integrator, measurement_noise, plant, "
            "process_noise, reference, t_final, ts)");
  EXPECT_EQ(ErrorOf("scenario: {t_final: ten}"), "c.yaml:1: scenario.t_final: expected a number, got 'ten'");
  EXPECT_EQ(ErrorOf("scenario: {t_final: -1}"), "c.yaml:1: scenario.t_final: -1 out of range (must be > 0)");
  EXPECT_EQ(ErrorOf("scenario: {plant: cubic}"),
            "c.yaml:1: scenario.plant: 'cubic' is not one of case_study, expression, mild, model, zero");
  EXPECT_EQ(ErrorOf("scenario: {initial_error: [1, 2]}"), "c.yaml:1: scenario.initial_error: expected a list of 3 numbers");
  EXPECT_EQ(ErrorOf("scenario: {ts: 0.0015, t_final: 3}"),
            "c.yaml:1: scenario: Scenario::ts = 0.0015 is not a multiple of dt = 0.001");
  EXPECT_EQ(ErrorOf("controller: {gains: {eta: -2}}"),
            "c.yaml:1: controller.gains.eta: gain 'eta' = -2 out of range [1e-06, 1000]");
  EXPECT_EQ(ErrorOf("controller: {gains: {etta: 1}}"), "c.yaml:1: controller.gains.etta: unknown gain 'etta'");
  EXPECT_EQ(ErrorOf("controller: {parts: {optimal: maybe}}"),
            "c.yaml:1: controller.parts.optimal: expected true or false, got 'maybe'");
  EXPECT_EQ(ErrorOf("controller: {preset: best}"), "c.yaml:1: controller.preset: 'best' is not one of default, paper, hold_manifold");
  EXPECT_EQ(ErrorOf("simulation: {}"), "c.yaml:1: simulation: unknown key (allowed: controller, scenario)");
  // The line is the offending value's (or key's) own line in the file.
  EXPECT_EQ(ErrorOf("scenario:\n  t_final: 1\n  ts: abc\n"), "c.yaml:3: scenario.ts: expected a number, got 'abc'");
  EXPECT_EQ(ErrorOf("scenario:\n  t_final: 1\n\n  integrater: rk4\n").rfind("c.yaml:4: scenario.integrater: unknown key", 0), 0u);
  EXPECT_EQ(ErrorOf("scenario: {t_final: 1}\ncontroller: [1, 2"), "c.yaml:2: YAML syntax error: end of sequence flow not found");
  EXPECT_EQ(ErrorOf("controller: {estimator_model: missing.json}").rfind("missing.json", 0), 0u);
}

// The optional laws are selected by name (docs/formats.md); the preset hold_manifold turns the target on.
TEST(SimConfig, OptionalLawsByName) {
  const SimConfig c = ParseSimConfig("controller: {tracking_target: hold_manifold, compensator_normalised: true}",
                                     "c.yaml", "");
  EXPECT_EQ(c.controller.tracking_target, TrackingTarget::kHoldManifold);
  EXPECT_TRUE(c.controller.compensator_normalised);
  EXPECT_EQ(ParseSimConfig("controller: {preset: hold_manifold}", "c.yaml", "").controller.tracking_target,
            TrackingTarget::kHoldManifold);
  EXPECT_EQ(ParseSimConfig("", "c.yaml", "").controller.tracking_target, TrackingTarget::kZero);
  EXPECT_EQ(ErrorOf("controller: {tracking_target: manifold}"),
            "c.yaml:1: controller.tracking_target: 'manifold' is not one of zero, hold_manifold");
}

TEST(SimConfig, GainsJson) {
  ControllerGains g;
  ApplyGainsJson(nlohmann::json::parse(R"({"gains": {"eta": 0.3, "q0": 2}})"), "p.json", &g);
  EXPECT_EQ(g[GainId::kEta], 0.3);
  EXPECT_EQ(g[GainId::kQ0], 2.0);
  try {
    ApplyGainsJson(nlohmann::json::parse(R"({"gains": {"eta": "big"}})"), "p.json", &g);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "p.json: gains.eta: expected a number, got \"big\"");
  }
}

// Noise as an intensity (a PSD, independent of ts): the per-sample variance is intensity / ts, whatever the
// order of the keys; variance and intensity together are refused.
TEST(SimConfig, NoiseIntensityIsVariancePerTs) {
  const SimConfig c = ParseSimConfig(
      "scenario:\n  process_noise: {intensity: 0.1, seed: 4}\n  measurement_noise: {intensity: 1.0e-6}\n"
      "  ts: 0.002\n  t_final: 1\n", "c.yaml", "");
  EXPECT_DOUBLE_EQ(c.scenario.process_noise_variance, 0.1 / 0.002);
  EXPECT_DOUBLE_EQ(c.scenario.measurement_noise_variance, 1e-6 / 0.002);
  EXPECT_EQ(c.scenario.process_seed, 4u);
  EXPECT_EQ(ErrorOf("scenario: {process_noise: {variance: 0.1, intensity: 0.1}}"),
            "c.yaml:1: scenario.process_noise: give variance or intensity, not both");
}

}  // namespace
}  // namespace t3tune
