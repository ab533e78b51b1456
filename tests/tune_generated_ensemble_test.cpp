// Generated scenario ensembles (tuning spec `scenarios.generate`): reproducible from the seed alone, member by
// member the documented SplitMix64 draws (re-implemented here), the right ranges and moments, merged into the
// scenario like listed members; malformed distributions and a count of 0 are one-line errors naming the key.
#include <gtest/gtest.h>

#include "t3tune/dynamics/builtin_plant.hpp"

#include <cmath>
#include <cstdint>
#include <set>
#include <string>

#include "t3tune/core/input_error.hpp"
#include "t3tune/io/sim_config.hpp"
#include "t3tune/tune/tuning_spec.hpp"

namespace t3tune {
namespace {

// The disturbance of a scenario on a built-in plant.
Disturbance DisturbanceOf(const Scenario& s) {
  const auto* plant = dynamic_cast<const BuiltinPlant*>(s.plant.get());
  EXPECT_NE(plant, nullptr);
  return plant != nullptr ? plant->plant().disturbance : Disturbance::kCaseStudy;
}

TuningSpec Parse(const std::string& text) { return ParseTuningSpec(text, "spec.yaml", ""); }

std::string Spec(const std::string& generate, const std::string& base = "{t_final: 1.0}") {
  return "variables: [eta]\nscenarios:\n  base: " + base + "\n  generate:\n" + generate;
}

const std::string kThousand =
    "    count: 1000\n"
    "    seed: 7\n"
    "    initial_error: {uniform: [[-1, 1], [-0.5, 0.5], [-1, 1]]}\n"
    "    measurement_noise.variance: {uniform: [0, 0.1]}\n"
    "    process_noise.variance: {normal: [0.02, 0.01], clip: [0, 0.1]}\n"
    "    measurement_noise.seed: {integer: [1, 6]}\n"
    "    disturbance: {choice: [case_study, zero]}\n";

std::string Dump(const TuningSpec& s) {
  std::string out;
  for (const SpecScenario& m : s.scenarios) out += m.name + " " + ScenarioToJson(m.config.scenario).dump() + "\n";
  return out;
}

// The documented stream, written out independently of the library: member m starts at
// SplitMix64(seed) ^ (m * 0xD1B54A32D192ED03) and draws SplitMix64 outputs in the spec's key order.
struct DocumentedStream {
  std::uint64_t state;
  DocumentedStream(std::uint64_t seed, std::uint64_t member) {
    state = seed;
    state = Next() ^ (member * 0xD1B54A32D192ED03ULL);
  }
  std::uint64_t Next() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * (static_cast<double>(Next() >> 11) * 0x1.0p-53); }
};

TEST(GeneratedEnsemble, ReproducibleFromTheSeedAloneAndIndependentOfTheCount) {
  const TuningSpec a = Parse(Spec(kThousand));
  const TuningSpec b = Parse(Spec(kThousand));
  ASSERT_EQ(a.scenarios.size(), 1000u);
  EXPECT_EQ(Dump(a), Dump(b));
  EXPECT_EQ(a.scenarios[0].name, "s0");
  EXPECT_EQ(a.scenarios[999].name, "s999");
  // The first 10 of 1000 are the 10 of a count of 10.
  std::string ten = kThousand;
  ten.replace(ten.find("1000"), 4, "10");
  const TuningSpec c = Parse(Spec(ten));
  ASSERT_EQ(c.scenarios.size(), 10u);
  for (size_t m = 0; m < 10; ++m) {
    EXPECT_EQ(ScenarioToJson(c.scenarios[m].config.scenario), ScenarioToJson(a.scenarios[m].config.scenario)) << m;
  }
  // Another seed, other samples.
  std::string other = kThousand;
  other.replace(other.find("seed: 7"), 7, "seed: 8");
  const TuningSpec d = Parse(Spec(other));
  int same = 0;
  for (size_t m = 0; m < 1000; ++m) same += d.scenarios[m].config.scenario.initial_error[0] == a.scenarios[m].config.scenario.initial_error[0];
  EXPECT_EQ(same, 0);
}

TEST(GeneratedEnsemble, MembersAreTheDocumentedDrawsBitForBit) {
  const TuningSpec s = Parse(Spec(kThousand));
  for (std::uint64_t m : {0ULL, 1ULL, 500ULL, 999ULL}) {
    DocumentedStream r(7, m);
    const Scenario& sc = s.scenarios[m].config.scenario;
    EXPECT_EQ(sc.initial_error[0], r.Uniform(-1, 1)) << m;
    EXPECT_EQ(sc.initial_error[1], r.Uniform(-0.5, 0.5)) << m;
    EXPECT_EQ(sc.initial_error[2], r.Uniform(-1, 1)) << m;
    EXPECT_EQ(sc.measurement_noise_variance, r.Uniform(0, 0.1)) << m;
    // normal: two draws, u1 in (0, 1] and u2 in [0, 1).
    const double u1 = static_cast<double>((r.Next() >> 11) + 1) * 0x1.0p-53;
    const double u2 = static_cast<double>(r.Next() >> 11) * 0x1.0p-53;
    const double z = std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586476925286766559 * u2);
    EXPECT_EQ(sc.process_noise_variance, std::min(std::max(0.02 + 0.01 * z, 0.0), 0.1)) << m;
    EXPECT_EQ(sc.measurement_seed, 1 + r.Next() % 6) << m;
    EXPECT_EQ(DisturbanceOf(sc), r.Next() % 2 == 0 ? Disturbance::kCaseStudy : Disturbance::kZero) << m;
  }
}

TEST(GeneratedEnsemble, SamplesHaveTheirRangesAndMoments) {
  const TuningSpec s = Parse(Spec(kThousand));
  const double n = 1000.0;
  double sum = 0.0, sum2 = 0.0, noise_sum = 0.0;
  std::set<std::uint64_t> seeds;
  int zero_disturbance = 0, clipped = 0;
  for (const SpecScenario& m : s.scenarios) {
    const Scenario& sc = m.config.scenario;
    ASSERT_GE(sc.initial_error[0], -1.0);
    ASSERT_LT(sc.initial_error[0], 1.0);
    ASSERT_GE(sc.initial_error[1], -0.5);
    ASSERT_LT(sc.initial_error[1], 0.5);
    ASSERT_GE(sc.measurement_noise_variance, 0.0);
    ASSERT_LT(sc.measurement_noise_variance, 0.1);
    ASSERT_GE(sc.process_noise_variance, 0.0);
    ASSERT_LE(sc.process_noise_variance, 0.1);
    clipped += sc.process_noise_variance == 0.0;
    sum += sc.initial_error[0];
    sum2 += sc.initial_error[0] * sc.initial_error[0];
    noise_sum += sc.process_noise_variance;
    seeds.insert(sc.measurement_seed);
    zero_disturbance += DisturbanceOf(sc) == Disturbance::kZero;
    EXPECT_EQ(sc.t_final, 1.0);  // the base is kept
  }
  // U(-1, 1): mean 0, variance 1/3; the mean of 1000 has sd 0.0183, 4 sd = 0.073.
  EXPECT_NEAR(sum / n, 0.0, 0.073);
  // The sample variance of 1000 uniforms has sd sqrt((1/5 - 1/9) / 1000) = 0.0094; 4 sd = 0.038.
  EXPECT_NEAR(sum2 / n - (sum / n) * (sum / n), 1.0 / 3.0, 0.038);
  // N(0.02, 0.01) clipped below at 0 (2 sd: 2.3 % of draws): the mean moves up by 0.01 * phi(2) - 0.02 * Phi(-2)
  // ~ 0.0001; the mean of 1000 has sd 0.00032, 4 sd = 0.0013.
  EXPECT_NEAR(noise_sum / n, 0.02, 0.0014);
  EXPECT_GT(clipped, 5);   // expected 22.8, sd 4.7
  EXPECT_LT(clipped, 45);
  EXPECT_EQ(seeds, (std::set<std::uint64_t>{1, 2, 3, 4, 5, 6}));
  EXPECT_NEAR(zero_disturbance, 500, 4 * std::sqrt(250.0));
}

TEST(GeneratedEnsemble, MergesWithTheBaseKeyByKeyAndFollowsTheProduct) {
  // The sampled variance keeps the base's measurement_noise.seed; vary's members come first, list's last.
  const TuningSpec s = Parse(
      "variables: [eta]\n"
      "scenarios:\n"
      "  base: {t_final: 1.0, measurement_noise: {variance: 0.5, seed: 42}}\n"
      "  vary: {initial_error: [[1, 0, 1], [0, 0, 1]]}\n"
      "  generate: {count: 3, measurement_noise.variance: {uniform: [0.1, 0.2]}}\n"
      "  list: [{name: last}]\n");
  ASSERT_EQ(s.scenarios.size(), 6u);
  EXPECT_EQ(s.scenarios[1].config.scenario.initial_error[0], 0.0);
  for (size_t m = 2; m < 5; ++m) {
    const Scenario& sc = s.scenarios[m].config.scenario;
    EXPECT_EQ(s.scenarios[m].name, "s" + std::to_string(m));
    EXPECT_EQ(sc.measurement_seed, 42u);
    EXPECT_GE(sc.measurement_noise_variance, 0.1);
    EXPECT_LT(sc.measurement_noise_variance, 0.2);
    DocumentedStream r(1, m - 2);  // seed 1 by default; members numbered within the generated block
    EXPECT_EQ(sc.measurement_noise_variance, r.Uniform(0.1, 0.2));
  }
  EXPECT_EQ(s.scenarios[5].name, "last");
  EXPECT_EQ(s.scenarios[5].config.scenario.measurement_noise_variance, 0.5);
}

void ExpectError(const std::string& generate, const std::string& fragment) {
  try {
    Parse(Spec(generate));
    ADD_FAILURE() << "accepted:\n" << generate;
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("spec.yaml:", 0), 0u) << msg;
    EXPECT_NE(msg.find(fragment), std::string::npos) << "message: " << msg << "\nwanted: " << fragment;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
}

TEST(GeneratedEnsemble, MalformedDistributionsAndCountsAreOneLineErrors) {
  ExpectError("    count: 0\n    initial_error: {uniform: [[-1, 1], [0, 1], [0, 1]]}\n",
              "scenarios.generate.count: expected an integer in [1, 10000000], got 0");
  ExpectError("    initial_error: {uniform: [[-1, 1], [0, 1], [0, 1]]}\n", "scenarios.generate: missing 'count'");
  ExpectError("    count: 4\n", "scenarios.generate: no scenario key to sample");
  ExpectError("    count: 4\n    t_final: 2.0\n", "scenarios.generate.t_final: expected a distribution");
  ExpectError("    count: 4\n    t_final: {gamma: [1, 2]}\n", "scenarios.generate.t_final.gamma: unknown key");
  ExpectError("    count: 4\n    t_final: {uniform: [1, 2], normal: [1, 2]}\n",
              "scenarios.generate.t_final: expected a distribution");
  ExpectError("    count: 4\n    t_final: {uniform: [2, 1]}\n",
              "scenarios.generate.t_final.uniform: lower 2 > upper 1");
  ExpectError("    count: 4\n    t_final: {uniform: [1, 2, 3]}\n",
              "scenarios.generate.t_final.uniform: expected [lower, upper]");
  ExpectError("    count: 4\n    initial_error: {uniform: [[-1, 1], [1, 0], [0, 1]]}\n",
              "scenarios.generate.initial_error.uniform[1]: lower 1 > upper 0");
  ExpectError("    count: 4\n    t_final: {normal: [1, -2]}\n",
              "scenarios.generate.t_final.normal[1]: stddev -2 < 0");
  ExpectError("    count: 4\n    t_final: {uniform: [1, 2], clip: [0, 3]}\n",
              "scenarios.generate.t_final.clip: only meaningful with normal");
  ExpectError("    count: 4\n    t_final: {uniform: [1, x]}\n",
              "scenarios.generate.t_final.uniform[1]: expected a number, got 'x'");
  ExpectError("    count: 4\n    disturbance: {choice: []}\n",
              "scenarios.generate.disturbance.choice: expected a non-empty list of values");
  ExpectError("    count: 4\n    measurement_noise.seed: {integer: [1, 2.5]}\n",
              "scenarios.generate.measurement_noise.seed.integer: expected integer bounds");
  ExpectError("    count: 4\n    measurement_noise..seed: {integer: [1, 2]}\n", "empty key in the dotted path");
  // A sampled value the scenario reader refuses names the generated member.
  ExpectError("    count: 4\n    t_final: {uniform: [-2, -1]}\n", "scenarios.generate (member 0)");
}

}  // namespace
}  // namespace t3tune
