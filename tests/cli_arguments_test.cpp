// Bad command lines, table-driven: every one is refused before any work with exactly one line on stderr that
// starts "t3tune: error: " and names the option, exit status 2, nothing on stdout, and nothing written.
// Covers the thread count (one meaning on every command: 0 = all cores, capped, whole numbers only) and the
// output location (a file where a directory is wanted, a directory where a file is wanted, a location that
// cannot be created or written).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "cli_run.hpp"

namespace t3tune {
namespace {

namespace fs = std::filesystem;

const std::string kData = T3TUNE_TEST_DATA_DIR;

struct BadCommandLine {
  std::vector<std::string> args;  // {dir}: a scratch directory, {file}: a file in it, {subdir}: a directory in it
  std::string expected;           // a substring of the one line
};

std::string Substitute(std::string arg, const std::string& dir) {
  const std::pair<std::string, std::string> keys[] = {
      {"{file}", dir + "/a_file"}, {"{subdir}", dir + "/a_dir"}, {"{dir}", dir}, {"{data}", kData}};
  for (const auto& [key, value] : keys) {
    for (size_t at = arg.find(key); at != std::string::npos; at = arg.find(key)) arg.replace(at, key.size(), value);
  }
  return arg;
}

using testing::ListTree;

void ExpectRefused(const BadCommandLine& c, const std::string& label) {
  const fs::path dir = fs::temp_directory_path() / ("t3tune_cli_arguments_" + std::to_string(::getpid())) / label;
  fs::remove_all(dir);
  fs::create_directories(dir / "a_dir");
  std::ofstream(dir / "a_file") << "not a directory\n";
  const fs::path logs = dir.string() + ".logs";
  fs::create_directories(logs);
  std::vector<std::string> args;
  std::string shown;
  for (const std::string& a : c.args) {
    args.push_back(Substitute(a, dir.string()));
    shown += " " + a;
  }
  const testing::ProgramRun r = testing::RunT3tune(args, logs.string());
  SCOPED_TRACE("t3tune" + shown + "\nstderr: " + r.err);
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
  EXPECT_EQ(r.err.rfind("t3tune: error: ", 0), 0u);
  EXPECT_NE(r.err.find(c.expected), std::string::npos) << "expected: " << c.expected;
  for (const char ch : r.err) EXPECT_TRUE(ch == '\n' || (ch >= 0x20 && ch < 0x7f)) << int(ch);
  EXPECT_EQ(ListTree(dir.string()), (std::vector<std::string>{"a_dir", "a_file"})) << "something was written";
  fs::remove_all(dir);
  fs::remove_all(logs);
}

// The command's required arguments with a valid output location, before the --threads option.
std::vector<std::string> CommandWithThreads(const std::string& command, const std::string& threads) {
  std::vector<std::string> a{command};
  if (command == "identify") {
    a.insert(a.end(), {"--data", "{data}/logs/valid_small.csv", "--out", "{dir}/new/model.json"});
  } else {
    a.insert(a.end(), {"--out", "{dir}/new"});
  }
  a.insert(a.end(), {"--threads", threads});
  return a;
}

class ThreadCountTest : public ::testing::TestWithParam<std::string> {};

TEST_P(ThreadCountTest, RefusesWhatIsNotACountTheMachineCanRun) {
  const std::string cmd = GetParam();
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const std::string over_cap = std::to_string(4 * cores + 1);
  const std::vector<BadCommandLine> cases = {
      {CommandWithThreads(cmd, "100000"), "--threads: 100000 is more than this machine runs usefully"},
      {CommandWithThreads(cmd, "50000"), "--threads: 50000 is more than this machine runs usefully"},
      {CommandWithThreads(cmd, over_cap), "--threads: " + over_cap + " is more than"},
      {CommandWithThreads(cmd, "-1"), "--threads: '-1' is negative"},
      {CommandWithThreads(cmd, "abc"), "--threads: expected a whole number"},
      {CommandWithThreads(cmd, "2.5"), "got '2.5'"},
      {CommandWithThreads(cmd, "1e3"), "got '1e3'"},
      {CommandWithThreads(cmd, "99999999999999999999999"), "got '99999999999999999999999'"},
      {CommandWithThreads(cmd, ""), "--threads: expected a whole number"},
      {CommandWithThreads(cmd, "+4"), "got '+4'"},
  };
  for (size_t k = 0; k < cases.size(); ++k) ExpectRefused(cases[k], cmd + std::to_string(k));
}

// 0 and the cap itself pass the thread check: the command then stops at the next check (its output
// location), which proves the count was accepted without running the long work.
TEST_P(ThreadCountTest, AcceptsZeroAndTheCap) {
  const std::string cmd = GetParam();
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  for (const std::string& threads : {std::string("0"), std::string("1"), std::to_string(4 * cores)}) {
    std::vector<std::string> a = CommandWithThreads(cmd, threads);
    const auto out = std::find(a.begin(), a.end(), "--out") + 1;
    *out = cmd == "identify" ? "{subdir}" : "{file}";
    ExpectRefused({a, cmd == "identify" ? "is a directory, not a file" : "is a file, not a directory"},
                  cmd + "_ok" + threads);
  }
}

INSTANTIATE_TEST_SUITE_P(EveryCommandWithThreads, ThreadCountTest,
                         ::testing::Values("tune", "identify", "run", "compare"));

TEST(OutputLocationTest, EveryCommandChecksWhereItWritesFirst) {
  const std::string model = "{data}/models/valid_t1.json";
  const std::vector<BadCommandLine> cases = {
      {{"plot", "--model", model, "--out", "{file}"}, "--out: '"},
      {{"plot", "--model", model, "--out", "{file}"}, "a_file' is a file, not a directory"},
      {{"plot", "--model", model, "--out", "{file}/figs"}, "is a file, so the directory cannot be created"},
      {{"plot", "--model", model, "--out", "/proc/t3tune_cli_test/figs"}, "cannot create it under '/proc'"},
      {{"plot", "--model", model, "--out", "/proc"}, "is not a writable directory"},
      {{"simulate", "--out", "{file}"}, "is a file, not a directory"},
      {{"simulate", "--out", "/proc/t3tune_cli_test"}, "cannot create it under '/proc'"},
      {{"export", "--preset", "default", "--out", "{file}"}, "is a file, not a directory"},
      {{"tune", "--out", "{file}", "--max-evaluations", "1"}, "is a file, not a directory"},
      {{"tune", "--out", "{file}/x/y"}, "is a file, so the directory cannot be created"},
      {{"compare", "--out", "{file}", "--seeds", "1"}, "is a file, not a directory"},
      {{"run", "--out", "/proc/t3tune_cli_test"}, "cannot create it under '/proc'"},
      {{"run", "--out", "{dir}/run", "--spec", "{dir}/no_such_spec.yaml"}, "no_such_spec.yaml"},
      {{"generate-log", "--out", "{subdir}"}, "is a directory, not a file"},
      {{"generate-log", "--out", "/proc/log.csv"}, "is not a writable directory"},
      {{"generate-log", "--out", "{file}/log.csv"}, "a_file' is a file, not a directory"},
      {{"identify", "--data", "{data}/logs/valid_small.csv", "--out", "{subdir}"}, "is a directory, not a file"},
      {{"identify", "--data", "{data}/logs/valid_small.csv", "--out", "{dir}/m.json", "--report", "{subdir}"},
       "--report: "},
      {{"replay", "--inputs", "{data}/configs/bad_replay_inputs.csv", "--out", "{subdir}"}, "is a directory, not a file"},
      {{"eval", "--model", model, "--points", "{data}/logs/valid_small.csv", "--out", "{subdir}"},
       "is a directory, not a file"},
      {{"simulate", "--out", ""}, "--out: empty path"},
  };
  for (size_t k = 0; k < cases.size(); ++k) ExpectRefused(cases[k], "out" + std::to_string(k));
}

// CLI11's own errors (unknown option, missing value) are one line too, with the user's bytes escaped.
TEST(CommandLineErrorTest, ParseErrorsAreOnePrintableLine) {
  const std::vector<BadCommandLine> cases = {
      {{"tune"}, "--out is required"},
      {{"simulate", "--bogus\x1b[31m"}, "\\x1b[31m"},
      {{"simulate", "--out"}, "--out"},
      {{"frobnicate"}, "A subcommand is required"},
      {{"identify", "--data", "{data}/logs/valid_small.csv", "--out", "{dir}/m.json", "--max-iterations", "x\ny"},
       "x\\ny"},
      // The bound every reader of a start count shares (tune_limits.hpp): a spec, a checkpoint, the option.
      {{"tune", "--out", "{dir}/new", "--starts", "10001"}, "--starts: Value 10001 not in range 1 to 10000"},
      {{"tune", "--out", "{dir}/new", "--starts", "0"}, "--starts: Value 0 not in range 1 to 10000"},
  };
  for (size_t k = 0; k < cases.size(); ++k) ExpectRefused(cases[k], "parse" + std::to_string(k));
}

}  // namespace
}  // namespace t3tune
