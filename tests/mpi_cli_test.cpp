// `t3tune tune` and `t3tune validate` under mpirun: any MPI ranks x threads layout writes the bytes of a plain
// run (more ranks than scenarios included, a multi-start spec); a rank killed mid-run or whose rollout throws
// brings the job down, its checkpoint survives, and --resume with another layout ends where the uninterrupted
// run ends. Skipped in builds without MPI.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "t3tune/core/atomic_file.hpp"
#include "t3tune/core/json_file.hpp"
#include "t3tune/tune/tune_checkpoint.hpp"
#include "tune_cli_support.hpp"

namespace t3tune {
namespace {

namespace fs = std::filesystem;

const std::string kSpecs = std::string(T3TUNE_TEST_DATA_DIR) + "/specs";

std::string FreshDir(const std::string& name) { return test::FreshDir("t3tune_mpi_cli_test", name); }
std::string Read(const std::string& path) { return ReadFileToString(path); }

#ifdef T3TUNE_MPIEXEC
// mpirun as CI runs it: as root, more ranks than the 2 cores.
std::vector<std::string> Mpirun(int ranks, const std::vector<std::string>& args) {
  std::vector<std::string> argv = {T3TUNE_MPIEXEC, "--allow-run-as-root", "--oversubscribe", "-np",
                                   std::to_string(ranks)};
#ifdef __SANITIZE_ADDRESS__
  // Open MPI's libraries have no frame pointers: only the slow unwinder reaches the frames through which
  // tests/sanitizer/lsan.supp suppresses their leaks at exit (the ranks only; docs/reliability.md).
  const char* lsan = std::getenv("LSAN_OPTIONS");
  argv.insert(argv.end(), {"-x", std::string("LSAN_OPTIONS=") + (lsan ? lsan : "") + ":fast_unwind_on_malloc=0"});
#endif
  argv.push_back(T3TUNE_BINARY);
  argv.insert(argv.end(), args.begin(), args.end());
  return argv;
}
#define T3TUNE_REQUIRE_MPI()
#else
std::vector<std::string> Mpirun(int, const std::vector<std::string>& args) { return args; }
#define T3TUNE_REQUIRE_MPI() GTEST_SKIP() << "built without MPI (T3TUNE_WITH_MPI)"
#endif

int RunMpi(int ranks, const std::vector<std::string>& args, const std::string& log_dir) {
  return test::Wait(test::SpawnCommand(Mpirun(ranks, args), log_dir));
}

void ExpectSameFiles(const std::string& a, const std::string& b, const std::vector<std::string>& names,
                     const std::string& what) {
  for (const std::string& n : names) EXPECT_EQ(Read(a + "/" + n), Read(b + "/" + n)) << what << ": " << n;
}

TEST(MpiTune, AnyRanksTimesThreadsWritesThePlainRunsBytes) {
  T3TUNE_REQUIRE_MPI();
  const std::vector<std::string> files = {"tuned.json", "history.csv", "summary.json"};
  const std::vector<std::string> common = {"tune", "--spec", kSpecs + "/short.yaml", "--quiet"};
  const std::string plain = FreshDir("tune_plain");
  std::vector<std::string> args = common;
  args.insert(args.end(), {"--out", plain, "--threads", "1"});
  ASSERT_EQ(test::RunProgram(args, plain), 0) << Read(plain + "/stderr.txt");
  // A multi-start run (under MPI its starts go one after the other on rank 0): both starts are in the bytes.
  const nlohmann::json starts = ReadJsonFile(plain + "/summary.json").at("starts");
  ASSERT_EQ(starts.size(), 2u);
  for (const auto& start : starts) EXPECT_GT(start.at("evaluations").get<int>(), 0);
  // short.yaml has 4 scenarios: 5 ranks leave rank 4 without a scenario.
  for (const auto& [ranks, threads] : std::vector<std::pair<int, int>>{{1, 1}, {1, 2}, {2, 1}, {2, 2}, {3, 1},
                                                                       {3, 2}, {5, 1}}) {
    const std::string dir = FreshDir("tune_np" + std::to_string(ranks) + "_t" + std::to_string(threads));
    args = common;
    args.insert(args.end(), {"--out", dir, "--threads", std::to_string(threads)});
    ASSERT_EQ(RunMpi(ranks, args, dir), 0) << Read(dir + "/stderr.txt");
    const std::string layout = std::to_string(ranks) + " ranks x " + std::to_string(threads) + " threads";
    ExpectSameFiles(plain, dir, files, layout);
    const nlohmann::json session = ReadJsonFile(dir + "/session.json");
    EXPECT_EQ(session.at("processes"), ranks) << layout;
    EXPECT_EQ(session.at("threads_per_process"), threads) << layout;
    // Only rank 0 writes: one summary line on stdout, nothing on stderr.
    EXPECT_EQ(Read(dir + "/stderr.txt"), "") << layout;
    if (ranks > 1) {
      // Per candidate: the command (8 B) and 3 variables (24 B) to every other rank; back, the scenarios of the
      // other ranks (rank 0 keeps ceil(4 / ranks)), 3 + 8 terms doubles (88 B) each.
      const int evaluations = ReadJsonFile(dir + "/summary.json").at("evaluations").get<int>();
      const int elsewhere = 4 - (4 + ranks - 1) / ranks;
      EXPECT_EQ(session.at("bytes_sent").get<double>(), evaluations * 32.0 * (ranks - 1)) << layout;
      EXPECT_EQ(session.at("bytes_received").get<double>(), evaluations * 88.0 * elsewhere) << layout;
    }
  }
}

TEST(MpiValidate, AnyRanksTimesThreadsWritesThePlainRunsBytes) {
  T3TUNE_REQUIRE_MPI();
  const std::vector<std::string> files = {"scenarios.csv", "summary.json"};
  const std::vector<std::string> common = {"validate", "--spec", kSpecs + "/generated_validation.yaml", "--params",
                                           kSpecs + "/validation_gains.json", "--no-plot"};
  const std::string plain = FreshDir("validate_plain");
  std::vector<std::string> args = common;
  args.insert(args.end(), {"--out", plain, "--threads", "1"});
  ASSERT_EQ(test::RunProgram(args, plain), 0) << Read(plain + "/stderr.txt");
  ASSERT_GT(ReadJsonFile(plain + "/summary.json").at("diverged").at("count").get<int>(), 0)
      << "no scenario diverged: the layouts' agreement on the failures is not tested";
  for (const auto& [ranks, threads] : std::vector<std::pair<int, int>>{{1, 1}, {1, 2}, {2, 1}, {2, 2}, {3, 1},
                                                                       {3, 2}}) {
    const std::string dir = FreshDir("validate_np" + std::to_string(ranks) + "_t" + std::to_string(threads));
    args = common;
    args.insert(args.end(), {"--out", dir, "--threads", std::to_string(threads)});
    ASSERT_EQ(RunMpi(ranks, args, dir), 0) << Read(dir + "/stderr.txt");
    ExpectSameFiles(plain, dir, files, std::to_string(ranks) + " ranks x " + std::to_string(threads) + " threads");
  }
}

TEST(MpiValidate, MoreRanksThanScenariosWritesThePlainRunsBytes) {
  T3TUNE_REQUIRE_MPI();
  const std::string plain = FreshDir("validate_two_plain"), wide = FreshDir("validate_two_np3");
  const std::string spec = plain + "/two.yaml";
  WriteFileAtomic(spec, "scenarios:\n  base: {t_final: 0.5}\n  generate:\n    count: 2\n"
                        "    initial_error: {uniform: [[-1, 1], [-1, 1], [-1, 1]]}\n");
  const std::vector<std::string> common = {"validate", "--spec", spec, "--params", kSpecs + "/validation_gains.json",
                                           "--no-plot", "--threads", "1"};
  std::vector<std::string> args = common;
  args.insert(args.end(), {"--out", plain + "/out"});
  ASSERT_EQ(test::RunProgram(args, plain), 0) << Read(plain + "/stderr.txt");
  args = common;
  args.insert(args.end(), {"--out", wide + "/out"});
  ASSERT_EQ(RunMpi(3, args, wide), 0) << Read(wide + "/stderr.txt");  // rank 2 has no scenario
  ExpectSameFiles(plain + "/out", wide + "/out", {"scenarios.csv", "summary.json"}, "3 ranks, 2 scenarios");
  EXPECT_EQ(ReadJsonFile(wide + "/out/session.json").at("processes"), 3);
}

TEST(MpiValidate, BadInputUnderMpirunIsOneLineAndExitStatusTwo) {
  T3TUNE_REQUIRE_MPI();
  const std::string dir = FreshDir("validate_bad_np3");
  const std::string spec = dir + "/zero.yaml";
  WriteFileAtomic(spec, "scenarios:\n  base: {t_final: 0.5}\n  generate:\n    count: 0\n"
                        "    initial_error: {uniform: [[-1, 1], [-1, 1], [-1, 1]]}\n");
  ASSERT_EQ(RunMpi(3, {"validate", "--spec", spec, "--params", kSpecs + "/validation_gains.json", "--no-plot",
                       "--out", dir + "/out"},
                   dir),
            2);
  // Every rank fails on the spec; rank 0 alone prints the line (mpirun adds its own notice below it).
  const std::string err = Read(dir + "/stderr.txt");
  const std::string line = "t3tune: error: " + spec +
                           ":4: scenarios.generate.count: expected an integer in [1, 10000000], got 0\n";
  const size_t at = err.find(line);
  EXPECT_NE(at, std::string::npos) << err;
  EXPECT_EQ(err.find("t3tune: error:", at + 1), std::string::npos) << err;
  EXPECT_EQ(err.find("t3tune: error:"), at) << err;
  EXPECT_FALSE(fs::exists(dir + "/out"));
}

// The pid of the given rank among mpirun's children (Open MPI puts OMPI_COMM_WORLD_RANK in each one's
// environment); -1 when not (yet) found.
pid_t RankPid(pid_t mpirun, int rank) {
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(entry.path() / "stat");
    std::string line;
    if (!std::getline(stat, line)) continue;
    // pid (comm) state ppid ...: comm may hold spaces, so read after the last ')'.
    std::istringstream rest(line.substr(line.rfind(')') + 1));
    std::string state;
    pid_t ppid = 0;
    rest >> state >> ppid;
    if (ppid != mpirun) continue;
    std::ifstream env(entry.path() / "environ");
    const std::string all((std::istreambuf_iterator<char>(env)), std::istreambuf_iterator<char>());
    if (all.find(std::string("OMPI_COMM_WORLD_RANK=") + std::to_string(rank) + '\0') != std::string::npos) {
      return static_cast<pid_t>(std::stol(name));
    }
  }
  return -1;
}

int CheckpointEvaluations(const std::string& path) {
  const TuneCheckpoint c = ReadCheckpoint(path);
  int n = c.has_initial ? 1 : 0;
  for (const auto& s : c.starts) n += static_cast<int>(s.size());
  return n;
}

// The two ways a rank ends a job: killed (mpirun notices) and a rollout that throws (MPI_Abort). Each runs
// short.yaml on 3 ranks x 1 thread with a checkpoint after every evaluation, ends it mid-run, checks the job
// failed with its checkpoint (in DIR.partial) whole and nothing else written, then resumes on 2 ranks x 2 threads and expects
// the bytes of an uninterrupted 1 process x 2 threads run. `end_job` gets mpirun's pid and the checkpoint's
// path while the job runs and returns once it has ended it (or seen it end); the interrupted run's stderr is
// returned for the caller's checks of the message.
std::string InterruptThenResumeWithAnotherLayout(const std::string& name, const std::vector<std::string>& mpirun_env,
                                                 const std::function<void(pid_t, const std::string&)>& end_job) {
  const std::vector<std::string> common = {"tune", "--spec", kSpecs + "/short.yaml", "--max-evaluations", "160",
                                           "--quiet"};
  const std::string ref = FreshDir(name + "_reference"), cut = FreshDir(name + "_interrupted");
  std::vector<std::string> args = common;
  args.insert(args.end(), {"--out", ref, "--threads", "2"});
  EXPECT_EQ(test::RunProgram(args, ref), 0) << Read(ref + "/stderr.txt");
  const int total = ReadJsonFile(ref + "/summary.json").at("evaluations").get<int>();

  args = common;
  args.insert(args.end(), {"--out", cut, "--threads", "1", "--checkpoint-interval", "0"});
  std::vector<std::string> argv = Mpirun(3, args);
  argv.insert(argv.begin() + 1, mpirun_env.begin(), mpirun_env.end());
  const pid_t mpirun = test::SpawnCommand(argv, cut);
  const std::string checkpoint = cut + ".partial/checkpoint.jsonl";  // staged there while the run lasts
  end_job(mpirun, checkpoint);
  const int status = test::Wait(mpirun);
  EXPECT_NE(status, 0) << "the job went on without rank 1";
  const std::string err = Read(cut + "/stderr.txt");
  EXPECT_FALSE(fs::exists(cut + "/tuned.json"));
  EXPECT_FALSE(fs::exists(cut + "/summary.json"));
  const int done = CheckpointEvaluations(checkpoint);  // it survived, whole (parsed without error)
  EXPECT_GE(done, 10);
  EXPECT_LT(done, total) << "the run ended before the failure";

  // Another layout: 2 ranks x 2 threads.
  args = common;
  args.insert(args.end(), {"--out", cut, "--threads", "2", "--resume"});
  EXPECT_EQ(RunMpi(2, args, cut), 0) << Read(cut + "/stderr.txt");
  ExpectSameFiles(ref, cut, {"tuned.json", "history.csv", "summary.json"}, name + ", resumed");
  const nlohmann::json session = ReadJsonFile(cut + "/session.json");
  EXPECT_EQ(session.at("replayed_evaluations").get<int>() + session.at("rollouts").get<int>() / 4, total);
  return err;
}

TEST(MpiTune, KilledRankThenResumeWithAnotherLayoutEndsLikeUninterrupted) {
  T3TUNE_REQUIRE_MPI();
  const std::string err = InterruptThenResumeWithAnotherLayout(
      "kill", {}, [](pid_t mpirun, const std::string& checkpoint) {
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
        pid_t victim = -1;
        while (std::chrono::steady_clock::now() < deadline) {
          if (victim < 0) victim = RankPid(mpirun, 1);
          if (victim > 0 && fs::exists(checkpoint) && CheckpointEvaluations(checkpoint) >= 10) break;
          std::this_thread::sleep_for(std::chrono::milliseconds(5));
        }
        ASSERT_GT(victim, 0) << "rank 1 not found";
        ASSERT_EQ(::kill(victim, SIGKILL), 0);
      });
  EXPECT_NE(err.find("signal 9"), std::string::npos) << err;  // mpirun names the rank that died and how
}

// Rank 1 throws on its 12th candidate (the executor's fault injection: a rollout failing there): 11
// evaluations are in the checkpoint, the job ends through MPI_Abort with the rank's one-line message.
TEST(MpiTune, RankWhoseRolloutThrowsAbortsTheJobThenResumeEndsLikeUninterrupted) {
  T3TUNE_REQUIRE_MPI();
  const std::string err = InterruptThenResumeWithAnotherLayout(
      "throw", {"-x", "T3TUNE_MPI_FAIL_AT=1:12"}, [](pid_t, const std::string&) {});
  const std::string line = "t3tune: MPI rank 1: a rollout failed: injected by T3TUNE_MPI_FAIL_AT=1:12; aborting the job\n";
  const size_t at = err.find(line);
  EXPECT_NE(at, std::string::npos) << err;
  EXPECT_EQ(err.find(line, at + 1), std::string::npos) << "the message is printed more than once:\n" << err;
  EXPECT_EQ(err.find("t3tune: MPI rank 0"), std::string::npos) << err;  // rank 0 did not fail, it was ended
  // (Open MPI then adds its own "MPI_ABORT was invoked on rank 1" notice, when its help system manages to.)
}

}  // namespace
}  // namespace t3tune
