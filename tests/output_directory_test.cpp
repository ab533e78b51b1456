// Output directories written as a whole or not at all, and locked while a run writes them: the library's
// OutputDirectory / OutputFiles, then every writing command end to end (a lock held by this test process, a
// failure at the last step, a full file system).
#include <gtest/gtest.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/mount.h>
#include <unistd.h>

#include <filesystem>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "t3tune/core/atomic_file.hpp"
#include "t3tune/core/input_error.hpp"
#include "t3tune/core/output_location.hpp"
#include "tune_cli_support.hpp"

namespace t3tune {
namespace {

namespace fs = std::filesystem;

const std::string kData = T3TUNE_TEST_DATA_DIR;

std::string FreshDir(const std::string& name) { return test::FreshDir("t3tune_output_directory_test", name); }

// Every regular file under `dir` (relative path -> contents).
std::map<std::string, std::string> Snapshot(const std::string& dir) {
  std::map<std::string, std::string> files;
  if (!fs::exists(dir)) return files;
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) files[fs::relative(e.path(), dir).string()] = ReadFileToString(e.path().string());
  }
  return files;
}

// An exclusive flock on a directory, held by this process for the scope.
class HeldLock {
 public:
  explicit HeldLock(const std::string& dir) : fd_(::open(dir.c_str(), O_RDONLY | O_DIRECTORY)) {
    if (fd_ < 0 || ::flock(fd_, LOCK_EX | LOCK_NB) != 0) throw std::runtime_error("cannot lock " + dir);
  }
  ~HeldLock() { ::close(fd_); }

 private:
  int fd_;
};

TEST(OutputDirectory, NewDirectoryAppearsOnlyAtCommit) {
  const std::string root = FreshDir("new");
  const std::string dir = root + "/out";
  {
    OutputDirectory out(dir, "--out");
    EXPECT_EQ(out.path(), dir + ".partial");
    WriteFileAtomic(out.path() + "/a.txt", "a");
    WriteFileAtomic(out.path() + "/sub/b.txt", "b");
    EXPECT_FALSE(fs::exists(dir));  // nothing under the final name while the run writes
    EXPECT_EQ(out.FinalName(out.path() + "/sub/b.txt"), dir + "/sub/b.txt");
    out.Commit();
  }
  EXPECT_EQ(Snapshot(dir), (std::map<std::string, std::string>{{"a.txt", "a"}, {"sub/b.txt", "b"}}));
  EXPECT_FALSE(fs::exists(dir + ".partial"));
}

TEST(OutputDirectory, ExistingDirectoryKeepsItsOtherFilesAndGetsTheNewOnes) {
  const std::string dir = FreshDir("existing");
  WriteFileAtomic(dir + "/a.txt", "old a");
  WriteFileAtomic(dir + "/sub/old.txt", "old sub");
  WriteFileAtomic(dir + "/user.txt", "not ours");
  {
    OutputDirectory out(dir, "--out");
    WriteFileAtomic(out.path() + "/a.txt", "new a");
    WriteFileAtomic(out.path() + "/sub/b.txt", "new b");
    out.Commit();
  }
  // a.txt and sub/ are replaced as a whole (sub/old.txt goes with the old sub/), user.txt stays.
  EXPECT_EQ(Snapshot(dir), (std::map<std::string, std::string>{
                               {"a.txt", "new a"}, {"sub/b.txt", "new b"}, {"user.txt", "not ours"}}));
  EXPECT_FALSE(fs::exists(dir + ".partial"));
}

TEST(OutputDirectory, FailureBeforeCommitLeavesTheOldDirectoryUntouched) {
  const std::string dir = FreshDir("failure");
  WriteFileAtomic(dir + "/a.txt", "old a");
  try {
    OutputDirectory out(dir, "--out");
    WriteFileAtomic(out.path() + "/a.txt", "new a");
    throw InputError("injected");
  } catch (const InputError&) {
  }
  EXPECT_EQ(Snapshot(dir), (std::map<std::string, std::string>{{"a.txt", "old a"}}));
  EXPECT_FALSE(fs::exists(dir + ".partial"));
}

TEST(OutputDirectory, KilledRunsLeftoverIsClearedOrKeptForResume) {
  const std::string root = FreshDir("leftover");
  const std::string dir = root + "/out";
  WriteFileAtomic(dir + ".partial/checkpoint.jsonl", "left by a killed run");
  {
    OutputDirectory keep(dir, "--out", /*keep_leftover=*/true);
    EXPECT_EQ(ReadFileToString(keep.path() + "/checkpoint.jsonl"), "left by a killed run");
    keep.KeepOnFailure();
  }  // no Commit: the leftover stays as the resume point
  EXPECT_TRUE(fs::exists(dir + ".partial/checkpoint.jsonl"));
  {
    OutputDirectory fresh(dir, "--out");
    EXPECT_TRUE(fs::is_empty(fresh.path()));
  }
  EXPECT_FALSE(fs::exists(dir + ".partial"));
  EXPECT_FALSE(fs::exists(dir));
}

TEST(OutputDirectory, CommitRefusesToReplaceADirectoryByAFileBeforeRenamingAnything) {
  const std::string dir = FreshDir("type_clash");
  WriteFileAtomic(dir + "/z.txt/inside", "a directory where the run writes a file");
  OutputDirectory out(dir, "--out");
  WriteFileAtomic(out.path() + "/a.txt", "new a");
  WriteFileAtomic(out.path() + "/z.txt", "new z");
  try {
    out.Commit();
    FAIL() << "Commit replaced a directory by a file";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(dir + "/z.txt"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir + "/a.txt"));  // checked before the first rename: nothing of the set appears
}

TEST(OutputDirectory, SecondHolderFailsAtOnce) {
  const std::string dir = FreshDir("second") + "/out";
  OutputDirectory first(dir, "--out");
  try {
    OutputDirectory second(dir, "--out");
    FAIL() << "two runs hold one output directory";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "--out: '" + dir + "' is in use by another t3tune run");
  }
}

TEST(OutputFileLock, SecondHolderFailsAtOnceAndAKilledRunsLockFileIsTakenOver) {
  const std::string dir = FreshDir("file_lock");
  const std::string model = dir + "/m.json";
  {
    const OutputFileLock first(model, "--out");
    EXPECT_TRUE(fs::exists(model + ".lock"));
    try {
      const OutputFileLock second(model, "--out");
      FAIL() << "two runs hold one output file";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), "--out: '" + model + "' is in use by another t3tune run");
    }
  }
  EXPECT_FALSE(fs::exists(model + ".lock"));  // removed on release
  // A killed run's lock file: its flock died with the process, so the file alone holds nothing.
  WriteFileAtomic(model + ".lock", "");
  { const OutputFileLock after_kill(model, "--out"); }
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(OutputFiles, TheSetAppearsTogetherOrNotAtAll) {
  const std::string dir = FreshDir("files");
  {
    OutputFiles files;
    WriteFileAtomic(files.Stage(dir + "/m.json"), "model");
    EXPECT_FALSE(fs::exists(dir + "/m.json"));
  }  // no Commit
  EXPECT_TRUE(fs::is_empty(dir));
  OutputFiles files;
  WriteFileAtomic(files.Stage(dir + "/m.json"), "model");
  WriteFileAtomic(files.Stage(dir + "/m.json.report.json"), "report");
  files.Commit();
  EXPECT_EQ(Snapshot(dir), (std::map<std::string, std::string>{{"m.json", "model"}, {"m.json.report.json", "report"}}));
}

// One writing command: its arguments for an output location, and whether that location is a directory or a
// model file (identify writes the file and its report beside it).
struct WritingCommand {
  std::string name;
  std::function<std::vector<std::string>(const std::string& out)> args;
  std::string a_file;              // one file it writes (relative to its directory)
  bool writes_directory = true;    // false: identify writes a model file and its report into an existing directory
  bool keeps_partial = false;      // tune, validate: a failed run's OUT.partial holds what --resume continues from
};

// A log for identify, made once per test process.
std::string IdentLogPath() {
  static const std::string path = [] {
    const std::string dir = FreshDir("ident_log");
    const std::string log = dir + "/log.csv";
    if (test::RunProgram({"generate-log", "--out", log, "--experiments", "2", "--experiment-seconds", "3", "--seed",
                          "3"},
                         dir) != 0) {
      throw std::runtime_error("generate-log failed: " + ReadFileToString(dir + "/stderr.txt"));
    }
    return log;
  }();
  return path;
}

std::vector<WritingCommand> WritingCommands() {
  const std::string configs = kData + "/configs", specs = kData + "/specs";
  return {
      {"simulate", [=](const std::string& out) {
         return std::vector<std::string>{"simulate", "--config", configs + "/short.yaml", "--out", out};
       }, "summary.json", true, false},
      {"export", [](const std::string& out) {
         return std::vector<std::string>{"export", "--preset", "default", "--out", out, "--name", "ctrl"};
       }, "ctrl.c", true, false},
      {"tune", [=](const std::string& out) {
         return std::vector<std::string>{"tune", "--spec", specs + "/short.yaml", "--max-evaluations", "3",
                                         "--threads", "1", "--quiet", "--out", out};
       }, "session.json", true, true},
      {"validate", [=](const std::string& out) {
         return std::vector<std::string>{"validate", "--spec", specs + "/generated_validation.yaml", "--params",
                                         specs + "/validation_gains.json", "--threads", "1", "--out", out};
       }, "histogram.png", true, true},
      {"compare", [](const std::string& out) {
         return std::vector<std::string>{"compare", "--seeds", "1", "--horizon", "3", "--process-intensities", "0",
                                         "--measurement-intensities", "0", "--threads", "1", "--out", out};
       }, "table2.json", true, false},
      {"plot", [=](const std::string& out) {
         return std::vector<std::string>{"plot", "--model", kData + "/models/valid_t3.json", "--out", out};
       }, "membership.png", true, false},
      {"identify", [](const std::string& out) {
         return std::vector<std::string>{"identify", "--data", IdentLogPath(), "--type", "t1", "--inputs", "z1,z2",
                                         "--mfs", "2,2", "--max-iterations", "3", "--threads", "1",
                                         "--out", out + "/m.json"};
       }, "m.json.report.json", false, false},
  };
}

// The error line: the last line of stderr (compare prints a progress line first).
std::string LastLine(const std::string& err) {
  const size_t end = err.empty() ? 0 : err.size() - 1;
  const size_t start = err.rfind('\n', end == 0 ? 0 : end - 1);
  return start == std::string::npos || end == 0 ? err : err.substr(start + 1);
}

class EveryWritingCommand : public ::testing::TestWithParam<size_t> {
 protected:
  WritingCommand command() const { return WritingCommands()[GetParam()]; }
};

std::string CommandName(const ::testing::TestParamInfo<size_t>& info) { return WritingCommands()[info.param].name; }

INSTANTIATE_TEST_SUITE_P(Commands, EveryWritingCommand, ::testing::Range<size_t>(0, 7), CommandName);

// The lock is on an output directory: every command that writes one (identify writes files, not a directory).
class EveryDirectoryWritingCommand : public EveryWritingCommand {};

std::vector<size_t> DirectoryWritingCommands() {
  std::vector<size_t> indices;
  for (size_t k = 0; k < WritingCommands().size(); ++k) {
    if (WritingCommands()[k].writes_directory) indices.push_back(k);
  }
  return indices;
}

INSTANTIATE_TEST_SUITE_P(Commands, EveryDirectoryWritingCommand, ::testing::ValuesIn(DirectoryWritingCommands()),
                         CommandName);

TEST_P(EveryDirectoryWritingCommand, FailsAtOnceWhileAnotherRunHoldsTheDirectory) {
  const WritingCommand c = command();
  const std::string root = FreshDir("locked_" + c.name), logs = FreshDir("locked_logs_" + c.name);
  const std::string dir = root + "/out";
  fs::create_directories(dir);
  WriteFileAtomic(dir + "/old.txt", "an earlier run's");
  const HeldLock lock(dir);
  EXPECT_EQ(test::RunProgram(c.args(dir), logs), 2);
  EXPECT_EQ(ReadFileToString(logs + "/stderr.txt"), "t3tune: error: --out: '" + dir + "' is in use by another t3tune run\n");
  EXPECT_EQ(Snapshot(dir), (std::map<std::string, std::string>{{"old.txt", "an earlier run's"}}));
  EXPECT_FALSE(fs::exists(dir + ".partial"));
}

TEST_P(EveryWritingCommand, AFailureAtTheLastStepLeavesTheOldDirectoryUntouched) {
  const WritingCommand c = command();
  const std::string dir = FreshDir("last_step_" + c.name), logs = FreshDir("last_step_logs_" + c.name);
  // The name of one of its files is taken by a directory: everything is written, then the commit fails.
  WriteFileAtomic(dir + "/" + c.a_file + "/inside.txt", "in the way");
  WriteFileAtomic(dir + "/old.txt", "an earlier run's");
  const std::map<std::string, std::string> before = Snapshot(dir);
  EXPECT_EQ(test::RunProgram(c.args(dir), logs), 2);
  const std::string err = LastLine(ReadFileToString(logs + "/stderr.txt"));
  EXPECT_EQ(err.rfind("t3tune: error: " + dir + "/" + c.a_file + ": is a directory", 0), 0u) << err;
  EXPECT_EQ(Snapshot(dir), before);
  if (!c.keeps_partial) {
    EXPECT_FALSE(fs::exists(dir + ".partial"));
  }
  EXPECT_FALSE(fs::exists(dir + "/m.json.partial"));
}

// A tmpfs of `bytes` mounted for the scope, or nothing when this process may not mount (then the test skips).
class SmallFileSystem {
 public:
  SmallFileSystem(const std::string& dir, long bytes) : dir_(dir) {
    mounted_ = ::mount("tmpfs", dir.c_str(), "tmpfs", 0, ("size=" + std::to_string(bytes)).c_str()) == 0;
  }
  ~SmallFileSystem() {
    if (mounted_) ::umount2(dir_.c_str(), MNT_DETACH);
  }
  bool mounted() const { return mounted_; }

 private:
  std::string dir_;
  bool mounted_ = false;
};

constexpr long kPage = 4096;

long PagesOf(const std::string& dir) {
  long pages = 0;
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) pages += (static_cast<long>(e.file_size()) + kPage - 1) / kPage;
  }
  return pages;
}

TEST_P(EveryWritingCommand, AFullDiskNamesTheReasonAndLeavesNoIncompleteSet) {
  const WritingCommand c = command();
  const std::string scratch = FreshDir("full_scratch_" + c.name), logs = FreshDir("full_logs_" + c.name);
  ASSERT_EQ(test::RunProgram(c.args(scratch), logs), 0) << ReadFileToString(logs + "/stderr.txt");
  const long needed = PagesOf(scratch);
  ASSERT_GE(needed, 1);
  // Room for all but the last page of the outputs: the run fails on its last write.
  const std::string mount_point = FreshDir("full_" + c.name);
  const long filler_pages = 4;
  const SmallFileSystem fs_small(mount_point, (needed + filler_pages) * kPage);
  if (!fs_small.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here (not permitted)";
  WriteFileAtomic(mount_point + "/filler", std::string(static_cast<size_t>((filler_pages + 1) * kPage), 'x'));
  const std::string dir = mount_point + "/out";
  if (!c.writes_directory) fs::create_directories(dir);
  EXPECT_EQ(test::RunProgram(c.args(dir), logs), 2);
  const std::string err = LastLine(ReadFileToString(logs + "/stderr.txt"));
  EXPECT_EQ(err.rfind("t3tune: error: " + dir, 0), 0u) << err;
  EXPECT_NE(err.find(": write failed: No space left on device\n"), std::string::npos) << err;
  if (c.writes_directory) {
    EXPECT_FALSE(fs::exists(dir)) << "an incomplete set under the final name";
  } else {
    EXPECT_TRUE(Snapshot(dir).empty()) << "an incomplete set under the final names";
  }
  if (!c.keeps_partial) {
    EXPECT_FALSE(fs::exists(dir + ".partial"));
  }
}

}  // namespace
}  // namespace t3tune
