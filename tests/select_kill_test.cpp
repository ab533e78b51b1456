// `t3tune identify --select` killed (SIGKILL: no handler runs) at 10 seeded points, then `--resume`: every time
// the same model, candidate table and report as the uninterrupted run, the wall times aside (the table's
// seconds column, the report's *seconds keys). A kill before the first (group, fold) fit finished leaves no
// progress (the resumed run fits everything); later kills leave OUT.selection-progress.jsonl.partial, whose
// fits the resumed run takes instead of running them (it says how many); Ctrl-C keeps that file too. The hook
// on its own (an in-memory store) gives the same table. And the refusals: a progress file of
// another log, of other options, or with an edited line, and a second run into an OUT another run is writing,
// are refused in one line with exit 2, nothing written.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "t3tune/core/atomic_file.hpp"
#include "t3tune/core/input_error.hpp"
#include "t3tune/ident/ident_data.hpp"
#include "t3tune/ident/ident_log.hpp"
#include "t3tune/ident/model_selection.hpp"
#include "t3tune/io/model_file.hpp"
#include "t3tune/tune/tune_checkpoint.hpp"
#include "tune_cli_support.hpp"
#include "workflows/identify_job.hpp"

namespace t3tune {
namespace {

namespace fs = std::filesystem;

const std::string kLog = std::string(T3TUNE_SOURCE_DIR) + "/datasets/case_study_var0.05.csv";
const std::string kOtherLog = std::string(T3TUNE_SOURCE_DIR) + "/datasets/case_study_var0.1.csv";

std::string Read(const std::string& path) { return ReadFileToString(path); }

// A small selection: 3 types x the MF counts x the weights, 4 folds, 5 iterations per fit. With the default
// 2 x 2: 4 groups x 4 folds = 16 (group, fold) fits of a nested t1 -> t2 -> t3 chain.
std::vector<std::string> SelectArgs(const std::string& log, const std::string& model, const std::string& mfs = "2,3",
                                    const std::string& regularisations = "1e-8,1e-2") {
  return {"identify", "--data", log, "--out", model, "--select", "--select-types", "t1,t2,t3", "--select-mfs", mfs,
          "--select-regularisations", regularisations, "--folds", "4", "--max-iterations", "5"};
}

// A table's text without its last column (seconds).
std::string WithoutLastColumn(const std::string& table) {
  std::istringstream in(table);
  std::string line, out;
  while (std::getline(in, line)) out += line.substr(0, line.rfind(',')) + "\n";
  return out;
}

// The report without any key ending in "seconds" (wall times).
nlohmann::json WithoutSeconds(nlohmann::json j) {
  if (j.is_object()) {
    nlohmann::json o = nlohmann::json::object();
    for (auto it = j.begin(); it != j.end(); ++it) {
      const std::string& k = it.key();
      if (k.size() >= 7 && k.compare(k.size() - 7, 7, "seconds") == 0) continue;
      o[k] = WithoutSeconds(it.value());
    }
    return o;
  }
  if (j.is_array()) {
    for (nlohmann::json& e : j) e = WithoutSeconds(e);
  }
  return j;
}

// ... and without the paths of the model and the table (each run here writes into its own directory).
std::string ReportWithoutSeconds(const std::string& path) {
  nlohmann::json report = WithoutSeconds(nlohmann::json::parse(Read(path)));
  EXPECT_EQ(report.at("model"), path.substr(0, path.size() - 12));
  report.erase("model");
  report.erase("table");
  return report.dump();
}

// Every output of the selection but the progress file, wall times removed.
struct Outputs {
  std::string model, table, report;
  bool operator==(const Outputs& o) const { return model == o.model && table == o.table && report == o.report; }
};

Outputs ReadOutputs(const std::string& model) {
  return {Read(model), WithoutLastColumn(Read(model + ".candidates.csv")), ReportWithoutSeconds(model + ".report.json")};
}

// Every file under `dir` with its bytes.
std::map<std::string, std::string> Snapshot(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) files[e.path().string()] = Read(e.path().string());
  }
  return files;
}

long RecordedFits(const std::string& progress) {
  return static_cast<long>(ReadChainedLines(Read(progress), progress, kSelectionProgressFormat).lines.size()) - 1;
}

// "resumed: N (group, fold) fits taken from ..." on stdout, or 0 without that line.
long ResumedFits(const std::string& stdout_text) {
  const size_t at = stdout_text.find("resumed: ");
  return at == std::string::npos ? 0 : std::stol(stdout_text.substr(at + 9));
}

// The hook on its own (SelectionOptions::progress), with a store in memory keyed by (group, fold).
class MemoryProgress : public SelectionProgress {
 public:
  using Key = std::pair<std::string, int>;
  bool Load(const SelectionFitKey& key, SelectionFoldFit* fit) override {
    const auto it = fits.find(KeyOf(key));
    if (it == fits.end()) return false;
    *fit = it->second;
    ++loaded;
    return true;
  }
  void Store(const SelectionFitKey& key, const SelectionFoldFit& fit) override {
    EXPECT_EQ(key.num_stages, 3);
    EXPECT_EQ(fit.held_out_rmse.size(), 3u);
    EXPECT_TRUE(fits.emplace(KeyOf(key), fit).second) << key.group.Name() << " fold " << key.fold << " stored twice";
    ++stored;
  }
  static Key KeyOf(const SelectionFitKey& k) { return {k.group.Name(), k.fold}; }

  std::map<Key, SelectionFoldFit> fits;
  int stored = 0, loaded = 0;
};

TEST(SelectionProgressHook, FitsTakenFromTheStoreGiveTheSameTableAndModel) {
  SelectionOptions o;
  o.mfs = {2, 3};
  o.regularisations = {1e-8, 1e-2};
  o.folds = 4;
  o.base.max_iterations = 5;
  o.num_threads = 2;
  const IdentData d = PrepareIdentData(ReadIdentLog(kLog), o.base.inputs, o.base.differentiator, o.base.split);
  const SelectionResult plain = SelectModel(d, o);

  MemoryProgress store;
  o.progress = &store;
  const SelectionResult stored = SelectModel(d, o);
  EXPECT_EQ(store.stored, 16);  // 4 groups x 4 folds, each once
  EXPECT_EQ(store.loaded, 0);
  EXPECT_EQ(WithoutLastColumn(stored.TableCsv()), WithoutLastColumn(plain.TableCsv()));

  // Every fit from the store: none is run (nothing stored), the table is the same bytes, seconds included
  // (they are recorded too), and the model (the choice refitted on the whole log) is the same.
  const SelectionResult replayed = SelectModel(d, o);
  EXPECT_EQ(store.stored, 16);
  EXPECT_EQ(store.loaded, 16);
  EXPECT_EQ(replayed.TableCsv(), stored.TableCsv());
  EXPECT_EQ(ModelToJson(replayed.model).dump(), ModelToJson(plain.model).dump());

  // The even folds from the store, the odd ones fitted (on 1 thread) and stored: the table but its seconds.
  MemoryProgress half;
  for (const auto& [key, fit] : store.fits) {
    if (key.second % 2 == 0) half.fits.emplace(key, fit);
  }
  o.progress = &half;
  o.num_threads = 1;
  const SelectionResult resumed = SelectModel(d, o);
  EXPECT_EQ(half.loaded, 8);
  EXPECT_EQ(half.stored, 8);
  EXPECT_EQ(WithoutLastColumn(resumed.TableCsv()), WithoutLastColumn(plain.TableCsv()));
  for (const auto& [key, fit] : store.fits) {
    EXPECT_EQ(half.fits.at(key).held_out_rmse, fit.held_out_rmse) << key.first << " fold " << key.second;
  }

  // A record of the wrong shape is refused before any fit.
  half.fits.begin()->second.held_out_rmse.pop_back();
  half.stored = 0;
  EXPECT_THROW(SelectModel(d, o), InputError);
  EXPECT_EQ(half.stored, 0);
}

TEST(SelectKill, SigkillAtTenSeededPointsThenResumeEndsWithTheUninterruptedBytes) {
  const std::string ref = test::FreshDir("t3tune_select_kill_test", "reference");
  std::vector<std::string> args = SelectArgs(kLog, ref + "/model.json");
  args.insert(args.end(), {"--threads", "2"});
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(test::RunProgram(args, ref), 0) << Read(ref + "/stderr.txt");
  const double ref_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const Outputs reference = ReadOutputs(ref + "/model.json");
  EXPECT_EQ(RecordedFits(ref + "/model.json.selection-progress.jsonl"), 16);
  EXPECT_FALSE(fs::exists(ref + "/model.json.selection-progress.jsonl.partial"));

  const std::vector<double> delays = test::KillPoints(ref_seconds);

  int identical = 0, with_progress = 0;
  for (size_t i = 0; i < delays.size(); ++i) {
    const std::string dir = test::FreshDir("t3tune_select_kill_test", "kill" + std::to_string(i));
    const std::string out = dir + "/out", model = out + "/model.json";
    const std::string partial = model + ".selection-progress.jsonl.partial";
    // Killed on 1 or 2 threads, resumed on 2: the fits are the same whatever the threads.
    std::vector<std::string> cut = SelectArgs(kLog, model);
    cut.insert(cut.end(), {"--threads", i % 2 == 0 ? "1" : "2"});
    const int status = test::SpawnAndKill(
        cut, dir,
        [&out] {
          fs::remove_all(out);
          fs::create_directories(out);
        },
        [&model] { return fs::exists(model); }, delays[i]);
    ASSERT_EQ(status, 128 + SIGKILL) << "point " << i << ": the run always finished before the kill";
    for (const char* name : {"", ".candidates.csv", ".report.json", ".selection-progress.jsonl"}) {
      EXPECT_FALSE(fs::exists(model + name)) << "point " << i << ": a killed run left " << model << name;
    }
    long recorded = 0;
    if (fs::exists(partial)) {
      recorded = RecordedFits(partial);
      with_progress += recorded > 0;
    }

    std::printf("point %zu: killed at %.2f s, %ld of 16 fits recorded\n", i, delays[i], recorded);
    std::fflush(stdout);  // before the next fork, whose child would write the buffer again
    std::vector<std::string> resume = SelectArgs(kLog, model);
    resume.insert(resume.end(), {"--threads", "2", "--resume"});
    ASSERT_EQ(test::RunProgram(resume, dir), 0) << "point " << i << ": " << Read(dir + "/stderr.txt");
    const bool same = ReadOutputs(model) == reference;
    EXPECT_TRUE(same) << "point " << i << " (" << delays[i] << " s)";
    identical += same;
    // The resumed run ran only the fits the killed one had not recorded.
    EXPECT_EQ(ResumedFits(Read(dir + "/stdout.txt")), recorded) << "point " << i;
    EXPECT_EQ(RecordedFits(model + ".selection-progress.jsonl"), 16) << "point " << i;
    EXPECT_FALSE(fs::exists(partial));
  }
  EXPECT_EQ(identical, 10);
  EXPECT_GE(with_progress, 1) << "no kill landed after a fit: the points do not test the resume";
}

// A finished selection's progress file: resuming from it runs no fit again (only the refit of the choice) and
// gives the same outputs; a torn last line (a kill while appending) is dropped and its fit run again.
TEST(SelectKill, ResumeFromAFinishedOrTornProgressFileGivesTheSameBytes) {
  const std::string dir = test::FreshDir("t3tune_select_kill_test", "torn");
  const std::string model = dir + "/model.json", progress = model + ".selection-progress.jsonl";
  std::vector<std::string> args = SelectArgs(kLog, model, "2");
  args.insert(args.end(), {"--threads", "2"});  // 2 groups x 4 folds
  ASSERT_EQ(test::RunProgram(args, dir), 0) << Read(dir + "/stderr.txt");
  const Outputs reference = ReadOutputs(model);
  ASSERT_EQ(RecordedFits(progress), 8);

  args.push_back("--resume");
  ASSERT_EQ(test::RunProgram(args, dir), 0) << Read(dir + "/stderr.txt");
  EXPECT_EQ(ResumedFits(Read(dir + "/stdout.txt")), 8);
  EXPECT_TRUE(ReadOutputs(model) == reference);

  // Cut the last line short, as a kill in the middle of its append would.
  const std::string text = Read(progress);
  WriteFileAtomic(progress + ".partial", text.substr(0, text.size() - 20));
  ASSERT_EQ(test::RunProgram(args, dir), 0) << Read(dir + "/stderr.txt");
  EXPECT_EQ(ResumedFits(Read(dir + "/stdout.txt")), 7);
  EXPECT_TRUE(ReadOutputs(model) == reference);
  EXPECT_EQ(RecordedFits(progress), 8);  // the torn line cut off, the refitted one appended
  EXPECT_FALSE(fs::exists(progress + ".partial"));
}

// Ctrl-C (SIGINT) after the first fit: exit 130, no output under its final name, the progress file kept and
// said so; --resume then continues from it to the uninterrupted run's outputs.
TEST(SelectKill, SigintKeepsTheProgressThatResumeContinues) {
  const std::string dir = test::FreshDir("t3tune_select_kill_test", "sigint");
  const std::string model = dir + "/model.json", partial = model + ".selection-progress.jsonl.partial";
  std::vector<std::string> args = SelectArgs(kLog, model, "2", "1e-8");  // 1 group x 4 folds
  args.insert(args.end(), {"--threads", "1"});
  ASSERT_EQ(test::RunProgram(args, dir), 0) << Read(dir + "/stderr.txt");
  const Outputs reference = ReadOutputs(model);

  int status = 0;
  for (int attempt = 0; attempt < 3; ++attempt) {  // a run that ended before the signal is started again
    for (const char* name : {"", ".candidates.csv", ".report.json", ".selection-progress.jsonl"}) {
      fs::remove(model + name);
    }
    const pid_t pid = test::Spawn(args, dir);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (!fs::exists(partial) && std::chrono::steady_clock::now() < deadline) ::usleep(2000);
    ::kill(pid, SIGINT);
    status = test::Wait(pid);
    if (status != 0) break;
  }
  ASSERT_EQ(status, 130) << Read(dir + "/stderr.txt");
  EXPECT_NE(Read(dir + "/stderr.txt").find("the finished fits are kept in " + partial + "; --resume continues"),
            std::string::npos)
      << Read(dir + "/stderr.txt");
  EXPECT_FALSE(fs::exists(model));
  const long recorded = RecordedFits(partial);
  EXPECT_GE(recorded, 1);

  args.push_back("--resume");
  ASSERT_EQ(test::RunProgram(args, dir), 0) << Read(dir + "/stderr.txt");
  EXPECT_EQ(ResumedFits(Read(dir + "/stdout.txt")), recorded);
  EXPECT_TRUE(ReadOutputs(model) == reference);
  EXPECT_FALSE(fs::exists(partial));
}

// Two runs into one OUT: while the first runs (it holds OUT.lock from before its first fit), a second run, with
// or without --resume, is refused in one line with exit 2 and touches nothing; the first then ends with the
// uninterrupted run's outputs. The first is stopped (SIGSTOP) while the second runs, so it cannot finish first.
TEST(SelectKill, ASecondRunIntoTheSameOutIsRefusedAndTheFirstEndsUnaffected) {
  const std::string ref = test::FreshDir("t3tune_select_kill_test", "lock_reference");
  std::vector<std::string> ref_args = SelectArgs(kLog, ref + "/model.json", "2", "1e-8");  // 1 group x 4 folds
  ref_args.insert(ref_args.end(), {"--threads", "1"});
  ASSERT_EQ(test::RunProgram(ref_args, ref), 0) << Read(ref + "/stderr.txt");
  const Outputs reference = ReadOutputs(ref + "/model.json");

  const std::string dir = test::FreshDir("t3tune_select_kill_test", "lock");
  const std::string first_logs = dir + "/first", second_logs = dir + "/second", out = dir + "/out";
  const std::string model = out + "/model.json", partial = model + ".selection-progress.jsonl.partial";
  for (const std::string& d : {first_logs, second_logs, out}) fs::create_directories(d);
  std::vector<std::string> args = SelectArgs(kLog, model, "2", "1e-8");
  args.insert(args.end(), {"--threads", "1"});
  const pid_t first = test::Spawn(args, first_logs);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!fs::exists(partial) && std::chrono::steady_clock::now() < deadline) ::usleep(2000);
  ::kill(first, SIGSTOP);
  const bool started = fs::exists(partial) && !fs::exists(model);  // the first is inside its selection
  std::map<std::string, std::string> before, after;
  std::vector<std::string> errors;
  if (started) {
    before = Snapshot(out);
    for (const bool resume : {false, true}) {
      std::vector<std::string> second = args;
      if (resume) second.push_back("--resume");
      EXPECT_EQ(test::RunProgram(second, second_logs), 2) << (resume ? "with --resume" : "without --resume");
      errors.push_back(Read(second_logs + "/stderr.txt"));
    }
    after = Snapshot(out);
  }
  ::kill(first, SIGCONT);
  ASSERT_EQ(test::Wait(first), 0) << Read(first_logs + "/stderr.txt");
  ASSERT_TRUE(started) << "the first run never wrote " << partial;
  for (const std::string& err : errors) {
    EXPECT_EQ(err, "t3tune: error: --out: '" + model + "' is in use by another t3tune run\n");
  }
  EXPECT_TRUE(after == before) << "a refused run changed the first run's files";
  EXPECT_TRUE(ReadOutputs(model) == reference);
  EXPECT_EQ(RecordedFits(model + ".selection-progress.jsonl"), 4);
  EXPECT_FALSE(fs::exists(partial));
  EXPECT_FALSE(fs::exists(model + ".lock"));  // removed when the first run released it
}

// Refused in one line, exit 2, before any fit and with every file as it was: a progress file of another log,
// of other options, or with an edited line; --resume without --select.
TEST(SelectKill, ResumeRefusesAnotherLogOtherOptionsOrAnEditedLine) {
  const std::string dir = test::FreshDir("t3tune_select_kill_test", "refuse");
  const std::string out = dir + "/out", model = out + "/model.json", progress = model + ".selection-progress.jsonl";
  fs::create_directories(out);
  std::vector<std::string> args = SelectArgs(kLog, model, "2", "1e-8");
  args.insert(args.end(), {"--threads", "2"});
  ASSERT_EQ(test::RunProgram(args, dir), 0) << Read(dir + "/stderr.txt");

  const auto expect_refused = [&](std::vector<std::string> a, const std::string& message) {
    a.push_back("--resume");
    const std::map<std::string, std::string> before = Snapshot(out);
    ASSERT_EQ(test::RunProgram(a, dir), 2) << message;
    const std::string err = Read(dir + "/stderr.txt");
    EXPECT_NE(err.find(message), std::string::npos) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_TRUE(Snapshot(out) == before) << message << ": files changed";
  };

  std::vector<std::string> other_log = SelectArgs(kOtherLog, model, "2", "1e-8");
  expect_refused(other_log, progress + ":1: identity.log: written by a selection on another log (its contents differ); "
                            "rerun without --resume");
  std::vector<std::string> other_seed = args;
  other_seed.insert(other_seed.end(), {"--seed", "2"});
  expect_refused(other_seed, progress + ":1: identity.options: written by a selection with other options (--seed "
                             "differs); rerun without --resume");

  // The second line's first held-out RMSE, one digit changed: its chained checksum no longer matches.
  std::string text = Read(progress);
  const size_t line2 = text.find('\n') + 1;
  const size_t at = text.find('.', text.find("\"held_out_rmse\":[", line2)) + 2;  // a digit of the fraction
  ASSERT_LT(at, text.find('\n', line2));
  text[at] = text[at] == '1' ? '2' : '1';
  WriteFileAtomic(progress, text);
  expect_refused(args, progress + ":2: checksum: does not match the contents (the file was edited or damaged); "
                       "rerun without --resume");

  std::vector<std::string> single = {"identify", "--data", kLog, "--out", model, "--resume"};
  expect_refused(single, "--resume: only with --select");
}

}  // namespace
}  // namespace t3tune
