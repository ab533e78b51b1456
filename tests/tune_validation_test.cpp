// Monte-Carlo validation: the Wilson interval against published values; `t3tune validate` on a generated
// ensemble of 1 000 scenarios agrees scenario by scenario with an independent loop over Simulate, its 95 %
// interval covers the diverged rate of 2 000 further draws of the same distributions, its quantiles are those
// of its own CSV; a count of 0 or a bad parameter file is one line and exit status 2, nothing written.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "t3tune/core/atomic_file.hpp"
#include "t3tune/core/csv_table.hpp"
#include "t3tune/core/json_file.hpp"
#include "t3tune/io/sim_config.hpp"
#include "t3tune/sim/rollout.hpp"
#include "t3tune/tune/tuning_spec.hpp"
#include "t3tune/tune/validation.hpp"
#include "tune_cli_support.hpp"

namespace t3tune {
namespace {

namespace fs = std::filesystem;

const std::string kSpecs = std::string(T3TUNE_TEST_DATA_DIR) + "/specs";
std::string FreshDir(const std::string& name) { return test::FreshDir("t3tune_validation_test", name); }
std::string Read(const std::string& path) { return ReadFileToString(path); }

TEST(WilsonInterval, MatchesPublishedValues) {
  // Newcombe (1998), Stat. Med. 17:857, Table I, method 3 (score interval without continuity correction).
  const RateInterval a = WilsonInterval(81, 263);
  EXPECT_NEAR(a.lower, 0.2553, 5e-5);
  EXPECT_NEAR(a.upper, 0.3662, 5e-5);
  const RateInterval b = WilsonInterval(15, 148);
  EXPECT_NEAR(b.lower, 0.0624, 5e-5);
  EXPECT_NEAR(b.upper, 0.1605, 5e-5);
  const RateInterval c = WilsonInterval(0, 20);
  EXPECT_EQ(c.lower, 0.0);
  EXPECT_NEAR(c.upper, 0.1611, 5e-5);
  const RateInterval d = WilsonInterval(1, 29);
  EXPECT_NEAR(d.lower, 0.0061, 5e-5);
  EXPECT_NEAR(d.upper, 0.1718, 5e-5);
  EXPECT_EQ(WilsonInterval(7, 7).upper, 1.0);
}

std::string GeneratedSpec(int count, int seed) {
  return "description: validation test\n"
         "objective: {w_rmse: 1.0, w_energy: 0.03, penalties: {diverged: 1000.0}}\n"
         "scenarios:\n"
         "  base: {t_final: 1.0, divergence_bound: 2.5}\n"
         "  generate:\n"
         "    count: " + std::to_string(count) + "\n"
         "    seed: " + std::to_string(seed) + "\n"
         "    initial_error: {uniform: [[-2, 2], [-1, 1], [-2, 2]]}\n"
         "    measurement_noise.variance: {uniform: [0, 0.05]}\n"
         "    measurement_noise.seed: {integer: [1, 1000000]}\n";
}

// The diverged flag of every member, by plain Simulate calls with the parameter file's gains.
std::vector<bool> BruteForceDiverged(const TuningSpec& spec, const std::string& params) {
  const nlohmann::json j = ReadJsonFile(params);
  std::vector<bool> diverged;
  for (const SpecScenario& m : spec.scenarios) {
    ControllerConfig c = m.config.controller;
    ApplyGainsJson(j, params, &c.gains);
    RolloutWorkspace ws(c);
    diverged.push_back(Simulate(c, m.config.scenario, &ws).diverged());
  }
  return diverged;
}

// Type-7 quantile of the finite values, written out here independently of the library.
double Quantile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const double h = p * static_cast<double>(v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(h));
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

TEST(ValidateCli, ThousandScenariosAgreeWithBruteForceAndTheIntervalCoversTheRate) {
  const std::string dir = FreshDir("thousand");
  const std::string spec_path = dir + "/validate.yaml", params = kSpecs + "/validation_gains.json";
  WriteFileAtomic(spec_path, GeneratedSpec(1000, 3));
  ASSERT_EQ(test::RunProgram({"validate", "--spec", spec_path, "--params", params, "--out", dir + "/out",
                              "--threads", "2"},
                             dir),
            0)
      << Read(dir + "/stderr.txt");
  const nlohmann::json summary = ReadJsonFile(dir + "/out/summary.json");
  const CsvTable csv = ReadCsv(dir + "/out/scenarios.csv");
  EXPECT_TRUE(fs::exists(dir + "/out/histogram.png"));
  ASSERT_EQ(summary.at("scenarios"), 1000);

  // Scenario by scenario, the same failures as plain rollouts of the same members.
  const std::vector<bool> same = BruteForceDiverged(ReadValidationSpec(spec_path), params);
  const std::vector<double>& flag = csv.Column("diverged", "scenarios.csv");
  ASSERT_EQ(flag.size(), 1000u);
  int count = 0;
  for (size_t s = 0; s < same.size(); ++s) {
    EXPECT_EQ(flag[s] != 0.0, same[s]) << "scenario " << s;
    count += same[s];
  }
  const nlohmann::json& d = summary.at("diverged");
  EXPECT_EQ(d.at("count").get<int>(), count);
  EXPECT_EQ(d.at("rate").get<double>(), count / 1000.0);
  ASSERT_GT(count, 50) << "too few failures for the interval to say anything";
  ASSERT_LT(count, 950);

  // 2 000 further members of the same distributions (another seed) estimate the true rate to +-0.02 (2 sd);
  // the 95 % interval from the first 1 000 must cover it.
  const std::vector<bool> more = BruteForceDiverged(ParseValidationSpec(GeneratedSpec(2000, 4), "more", ""), params);
  const double rate = static_cast<double>(std::count(more.begin(), more.end(), true)) / 2000.0;
  const double lower = d.at("interval").at("lower").get<double>(), upper = d.at("interval").at("upper").get<double>();
  EXPECT_LE(lower, rate);
  EXPECT_GE(upper, rate);
  EXPECT_LT(upper - lower, 0.07);  // n = 1000: a half-width of ~1.96 * sqrt(p (1 - p) / n) <= 0.031

  // The quantiles are those of the finished rollouts in the CSV.
  const std::vector<double>& rmse = csv.Column("tracking_rmse", "scenarios.csv");
  std::vector<double> finished;
  for (size_t s = 0; s < rmse.size(); ++s) {
    if (flag[s] == 0.0) finished.push_back(rmse[s]);
  }
  const nlohmann::json& q = summary.at("tracking_rmse");
  EXPECT_EQ(q.at("count").get<size_t>(), finished.size());
  EXPECT_DOUBLE_EQ(q.at("median").get<double>(), Quantile(finished, 0.5));
  EXPECT_DOUBLE_EQ(q.at("q95").get<double>(), Quantile(finished, 0.95));
  EXPECT_EQ(q.at("max").get<double>(), *std::max_element(finished.begin(), finished.end()));
  // The worst scenarios: the highest costs, in decreasing order.
  const std::vector<double>& cost = csv.Column("cost", "scenarios.csv");
  const nlohmann::json& worst = summary.at("worst");
  ASSERT_EQ(worst.size(), 10u);
  EXPECT_EQ(worst[0].at("cost").get<double>(), *std::max_element(cost.begin(), cost.end()));
  for (size_t k = 1; k < worst.size(); ++k) EXPECT_GE(worst[k - 1].at("cost"), worst[k].at("cost"));
  EXPECT_EQ(cost[worst[3].at("scenario").get<size_t>()], worst[3].at("cost").get<double>());
}

TEST(ValidateCli, BadInputIsOneLineAndExitStatusTwo) {
  const std::string dir = FreshDir("bad");
  const std::string spec_path = dir + "/zero.yaml";
  std::string text = GeneratedSpec(5, 1);
  text.replace(text.find("count: 5"), 8, "count: 0");
  WriteFileAtomic(spec_path, text);
  EXPECT_EQ(test::RunProgram({"validate", "--spec", spec_path, "--params", kSpecs + "/validation_gains.json",
                              "--out", dir + "/out"},
                             dir),
            2);
  EXPECT_EQ(Read(dir + "/stderr.txt"), "t3tune: error: " + spec_path +
                                           ":6: scenarios.generate.count: expected an integer in [1, 10000000], got 0\n");
  EXPECT_FALSE(fs::exists(dir + "/out"));
  const std::string good = dir + "/good.yaml";
  WriteFileAtomic(good, GeneratedSpec(5, 1));
  WriteFileAtomic(dir + "/gains.json", R"({"gains": {"etta": 1.0}})");
  EXPECT_EQ(test::RunProgram({"validate", "--spec", good, "--params", dir + "/gains.json", "--out", dir + "/out"}, dir),
            2);
  const std::string err = Read(dir + "/stderr.txt");
  EXPECT_NE(err.find(dir + "/gains.json"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_FALSE(fs::exists(dir + "/out"));
}

}  // namespace
}  // namespace t3tune
