// `t3tune validate` killed (SIGKILL: no handler runs) at 10 seeded points, then `--resume`: every time the same
// scenarios.csv and summary.json as the uninterrupted run. A kill before the first block finished leaves no
// progress (the resumed run simulates everything); later kills leave progress.jsonl in DIR.partial, whose
// scenarios the resumed run takes instead of simulating (session.json's rollouts says how many it ran).
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "t3tune/core/atomic_file.hpp"
#include "t3tune/core/json_file.hpp"
#include "t3tune/core/input_error.hpp"
#include "t3tune/tune/tune_checkpoint.hpp"
#include "t3tune/tune/validation.hpp"
#include "tune_cli_support.hpp"

namespace t3tune {
namespace {

namespace fs = std::filesystem;

std::string Read(const std::string& path) { return ReadFileToString(path); }

// 192 generated members of 3 s: a few seconds on 2 threads, in 24 blocks of 8.
std::string WriteSpec(const std::string& dir) {
  const std::string path = dir + "/validation.yaml";
  std::ofstream(path) << "scenarios:\n"
                         "  base: {t_final: 3.0, divergence_bound: 2.5}\n"
                         "  generate:\n"
                         "    count: 192\n"
                         "    seed: 5\n"
                         "    initial_error: {uniform: [[-2, 2], [-1, 1], [-2, 2]]}\n"
                         "    measurement_noise.variance: {uniform: [0, 0.05]}\n"
                         "    measurement_noise.seed: {integer: [1, 1000000]}\n";
  return path;
}

TEST(ValidateKill, SigkillAtTenSeededPointsThenResumeEndsWithTheUninterruptedBytes) {
  const std::string ref = test::FreshDir("t3tune_validate_kill_test", "reference");
  const std::string spec = WriteSpec(ref);
  const std::string params = std::string(T3TUNE_TEST_DATA_DIR) + "/specs/validation_gains.json";
  const std::vector<std::string> common = {"validate", "--params", params, "--spec", spec, "--no-plot",
                                           "--threads", "2"};
  std::vector<std::string> args = common;
  args.insert(args.end(), {"--out", ref + "/out"});
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(test::RunProgram(args, ref), 0) << Read(ref + "/stderr.txt");
  const double ref_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(ReadJsonFile(ref + "/out/session.json").at("rollouts").get<long long>(), 192);

  const std::vector<double> delays = test::KillPoints(ref_seconds);

  int identical = 0, with_progress = 0;
  for (size_t i = 0; i < delays.size(); ++i) {
    const std::string dir = test::FreshDir("t3tune_validate_kill_test", "kill" + std::to_string(i));
    const std::string out = dir + "/out";
    std::vector<std::string> cut = common;
    cut.insert(cut.end(), {"--out", out});
    const int status = test::SpawnAndKill(cut, dir, out, delays[i]);
    ASSERT_EQ(status, 128 + SIGKILL) << "point " << i << ": the run always finished before the kill";
    EXPECT_FALSE(fs::exists(out)) << "point " << i << ": a killed run left files under the final name";
    long long recorded = 0;
    const std::string progress = out + ".partial/progress.jsonl";
    if (fs::exists(progress)) {
      ++with_progress;
      recorded = static_cast<long long>(ReadChainedLines(Read(progress), progress, kValidationProgressFormat).lines.size()) - 1;
    }

    std::vector<std::string> resume = cut;
    resume.push_back("--resume");
    ASSERT_EQ(test::RunProgram(resume, dir), 0) << "point " << i << ": " << Read(dir + "/stderr.txt");
    const bool same = Read(out + "/scenarios.csv") == Read(ref + "/out/scenarios.csv") &&
                      Read(out + "/summary.json") == Read(ref + "/out/summary.json");
    EXPECT_TRUE(same) << "point " << i << " (" << delays[i] << " s)";
    identical += same;
    // The resumed run simulated only what the killed one had not recorded.
    EXPECT_EQ(ReadJsonFile(out + "/session.json").at("rollouts").get<long long>(), 192 - recorded) << "point " << i;
    EXPECT_FALSE(fs::exists(out + ".partial"));
  }
  EXPECT_EQ(identical, 10);
  EXPECT_GE(with_progress, 1) << "no kill landed after a block: the points do not test the resume";
}

// A progress file of another validation (other gains) is refused naming the file and line before any rollout;
// an edited outcome breaks its line's checksum.
TEST(ValidateKill, ResumeRefusesAnotherValidationsOrAnEditedProgressFile) {
  const std::string dir = test::FreshDir("t3tune_validate_kill_test", "refuse");
  const std::string spec = std::string(T3TUNE_TEST_DATA_DIR) + "/specs/generated_validation.yaml";
  const std::string params = std::string(T3TUNE_TEST_DATA_DIR) + "/specs/validation_gains.json";
  ASSERT_EQ(test::RunProgram({"validate", "--params", params, "--spec", spec, "--no-plot", "--threads", "1", "--out",
                              dir + "/a"},
                             dir),
            0)
      << Read(dir + "/stderr.txt");
  const std::string other = dir + "/other_gains.json";
  std::ofstream(other) << "{\"gains\": {\"l11\": 2.0}}";
  ASSERT_EQ(test::RunProgram({"validate", "--params", other, "--spec", spec, "--no-plot", "--threads", "1", "--out",
                              dir + "/a", "--resume"},
                             dir),
            2);
  const std::string err = Read(dir + "/stderr.txt");
  EXPECT_NE(err.find(dir + "/a.partial/progress.jsonl:1: identity: written by a different validation"),
            std::string::npos)
      << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;

  std::string text = Read(dir + "/a/progress.jsonl");
  const size_t at = text.find("\"diverged\":false");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 16, "\"diverged\":true ");
  WriteFileAtomic(dir + "/a/progress.jsonl", text);
  fs::remove_all(dir + "/a.partial");
  ASSERT_EQ(test::RunProgram({"validate", "--params", params, "--spec", spec, "--no-plot", "--threads", "1", "--out",
                              dir + "/a", "--resume"},
                             dir),
            2);
  EXPECT_NE(Read(dir + "/stderr.txt").find("checksum: does not match"), std::string::npos) << Read(dir + "/stderr.txt");
}

}  // namespace
}  // namespace t3tune
