// `t3tune tune` killed (SIGKILL: no handler runs) at 10 seeded points, then `--resume`: every time the same
// bytes as the uninterrupted run. The points include kills before the first checkpoint (the run is lost and
// --resume starts it over) and kills after checkpoints (--resume replays them).
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "t3tune/core/atomic_file.hpp"
#include "t3tune/core/json_file.hpp"
#include "tune_cli_support.hpp"

namespace t3tune {
namespace {

namespace fs = std::filesystem;

const std::string kShortSpec = std::string(T3TUNE_TEST_DATA_DIR) + "/specs/short.yaml";

std::string Read(const std::string& path) { return ReadFileToString(path); }

TEST(TuneKill, SigkillAtTenSeededPointsThenResumeEndsWithTheUninterruptedBytes) {
  const std::vector<std::string> common = {"tune", "--spec", kShortSpec, "--max-evaluations", "60", "--quiet"};
  const std::string ref = test::FreshDir("t3tune_tune_kill_test", "reference");
  std::vector<std::string> args = common;
  args.insert(args.end(), {"--out", ref + "/out", "--threads", "2"});
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(test::RunProgram(args, ref), 0) << Read(ref + "/stderr.txt");
  const double ref_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // The kill points: seconds after the start, drawn from a fixed seed over the reference run's duration; the
  // first is 0 (killed before anything is written).
  const std::vector<double> delays = test::KillPoints(ref_seconds);

  int identical = 0, before_first_checkpoint = 0, after_a_checkpoint = 0;
  for (size_t i = 0; i < delays.size(); ++i) {
    const std::string dir = test::FreshDir("t3tune_tune_kill_test", "kill" + std::to_string(i));
    const std::string out = dir + "/out";
    // Every other run checkpoints after each evaluation; the others at the default interval (10 s), which a
    // run this short never reaches: those are kills before the first checkpoint.
    std::vector<std::string> cut = common;
    cut.insert(cut.end(), {"--out", out, "--threads", i % 2 == 0 ? "1" : "2"});
    if (i % 2 == 1) cut.insert(cut.end(), {"--checkpoint-interval", "0"});
    const int status = test::SpawnAndKill(cut, dir, out, delays[i]);
    ASSERT_EQ(status, 128 + SIGKILL) << "point " << i << ": the run always finished before the kill";
    EXPECT_FALSE(fs::exists(out)) << "point " << i << ": a killed run left files under the final name";
    const bool checkpointed = fs::exists(out + ".partial/checkpoint.jsonl");
    (checkpointed ? after_a_checkpoint : before_first_checkpoint) += 1;

    std::vector<std::string> resume = common;
    resume.insert(resume.end(), {"--out", out, "--threads", "2", "--resume"});
    ASSERT_EQ(test::RunProgram(resume, dir), 0) << "point " << i << ": " << Read(dir + "/stderr.txt");
    if (!checkpointed) {
      EXPECT_NE(Read(dir + "/stderr.txt").find("no checkpoint in " + out + ": starting the run from the beginning"),
                std::string::npos)
          << Read(dir + "/stderr.txt");
    }
    const bool same = Read(out + "/tuned.json") == Read(ref + "/out/tuned.json") &&
                      Read(out + "/history.csv") == Read(ref + "/out/history.csv") &&
                      Read(out + "/summary.json") == Read(ref + "/out/summary.json");
    EXPECT_TRUE(same) << "point " << i << " (" << delays[i] << " s)";
    identical += same;
    EXPECT_FALSE(fs::exists(out + ".partial"));
  }
  EXPECT_EQ(identical, 10);
  EXPECT_GE(before_first_checkpoint, 1);
  EXPECT_GE(after_a_checkpoint, 1) << "no kill landed after a checkpoint: the points do not test replay";
}

}  // namespace
}  // namespace t3tune
