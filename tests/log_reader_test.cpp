// Malformed identification logs: each gives its one-line message naming file and line, and
// `t3tune identify` exits with status 2 on it.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>  // getpid: CTest runs tests as parallel processes, each needs its own file

#include "t3tune/ident/ident_log.hpp"
#include "t3tune/core/input_error.hpp"

namespace t3tune {
namespace {

std::string LogPath(const std::string& name) { return std::string(T3TUNE_TEST_DATA_DIR) + "/logs/" + name; }

struct BadLog {
  const char* file;
  const char* message;  // after "PATH"
};

const BadLog kBadLogs[] = {
    {"empty.csv", ": empty file (expected a header row)"},
    {"header_only.csv", ":1: only 0 data rows; identification needs at least 20"},
    {"too_few_rows.csv", ":6: only 5 data rows; identification needs at least 20"},
    {"missing_column.csv", ":1: missing column 'z3' (have: t, z1, z2, u1, u2)"},
    {"non_numeric.csv", ":6: column 'z2': 'abc' is not a number"},
    {"nan_cell.csv", ":5: column 'z1': value 'nan' is not finite"},
    {"inf_cell.csv", ":9: column 'z3': value '-inf' is not finite"},
    {"time_decreasing.csv",
     ":11: column 't': time 0.05 is not greater than 0.08 on line 10; time must increase strictly"},
    {"time_repeated.csv",
     ":13: column 't': time 0.1 is not greater than 0.1 on line 12; time must increase strictly"},
    {"wrong_cell_count.csv", ":8: expected 6 cells, got 5"},
    {"duplicate_column.csv", ":1: duplicate column 'z1'"},
    {"empty_cell.csv", ":10: column 'u1': '' is not a number"},
    {"no_header.csv", ":1: expected a header row of column names, got numbers"},
    {"no_long_segment.csv",
     ":1: no segment of at least 7 consecutive rows (time steps above 5 x the median step 0.01 s split the log)"},
};

std::string ReadError(const std::string& path) {
  try {
    ReadIdentLog(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(LogReader, MalformedLogsGiveTheirMessages) {
  for (const BadLog& bad : kBadLogs) {
    const std::string path = LogPath(bad.file);
    EXPECT_EQ(ReadError(path), path + bad.message) << bad.file;
  }
}

TEST(LogReader, ValidLogHasSegmentsAndSteps) {
  const IdentLog log = ReadIdentLog(LogPath("valid_small.csv"));
  EXPECT_EQ(log.header_line, 2);
  EXPECT_EQ(log.NumRows(), 24u);
  ASSERT_EQ(log.segments.size(), 1u);
  EXPECT_EQ(log.segments[0].NumRows(), 24);
  EXPECT_NEAR(log.median_step, 0.01, 1e-12);
  EXPECT_FALSE(log.HasColumn("F_true"));
}

TEST(LogReader, GapsSplitSegmentsAndShortOnesAreDropped) {
  std::ostringstream text;
  text << "t,z1,z2,z3,u1,u2\n";
  // 10 rows, a gap, 3 rows (dropped: < 7), a gap, 12 rows with jittered steps.
  double t = 0.0;
  for (int k = 0; k < 10; ++k, t += 0.01) text << t << ",0,0,0,0,0\n";
  t += 1.0;
  for (int k = 0; k < 3; ++k, t += 0.01) text << t << ",0,0,0,0,0\n";
  t += 1.0;
  for (int k = 0; k < 12; ++k, t += (k % 2 ? 0.008 : 0.012)) text << t << ",0,0,0,0,0\n";
  const IdentLog log = ParseIdentLog(text.str(), "mem.csv");
  ASSERT_EQ(log.segments.size(), 2u);
  EXPECT_EQ(log.segments[0].begin, 0);
  EXPECT_EQ(log.segments[0].end, 10);
  EXPECT_EQ(log.segments[1].begin, 13);
  EXPECT_EQ(log.segments[1].end, 25);
  EXPECT_EQ(log.dropped_segments, 1);
  EXPECT_EQ(log.dropped_rows, 3);
}

TEST(LogReader, InputNamesAreChecked) {
  const std::string path = LogPath("valid_small.csv");
  const IdentLog log = ReadIdentLog(path);
  EXPECT_NO_THROW(log.CheckInputNames({"z1", "t", "u2"}));
  auto message = [&](const std::vector<std::string>& names) {
    try {
      log.CheckInputNames(names);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(message({"z1", "e3"}),
            path + ":2: model input 'e3' is not a column of the log (have: t, z1, z2, z3, u1, u2)");
  EXPECT_EQ(message({"F_true"}), path + ":2: model input 'F_true' is the truth column; it cannot be a model input");
  EXPECT_EQ(message({"z1", "z1"}), path + ":2: model input 'z1' is listed twice");
}

// Runs the program; returns its exit status and its standard error.
int RunProgram(const std::string& args, std::string* err) {
  const std::string err_path = ::testing::TempDir() + "ident_cli_err_" + std::to_string(getpid()) + ".txt";
  const std::string cmd = std::string(T3TUNE_BINARY) + " " + args + " >/dev/null 2>" + err_path;
  const int raw = std::system(cmd.c_str());
  std::ifstream in(err_path);
  std::stringstream ss;
  ss << in.rdbuf();
  *err = ss.str();
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

TEST(LogReader, IdentifyCommandExitsTwoOnMalformedLogs) {
  const std::string out = ::testing::TempDir() + "ident_bad_model.json";
  for (const BadLog& bad : kBadLogs) {
    const std::string path = LogPath(bad.file);
    std::string err;
    EXPECT_EQ(RunProgram("identify --data " + path + " --out " + out, &err), 2) << bad.file;
    EXPECT_EQ(err, "t3tune: error: " + path + bad.message + "\n") << bad.file;
  }
  std::string err;
  EXPECT_EQ(RunProgram("identify --data " + LogPath("valid_small.csv") + " --inputs z1,e3 --out " + out, &err), 2);
  EXPECT_NE(err.find("model input 'e3' is not a column of the log"), std::string::npos) << err;
  EXPECT_EQ(RunProgram("identify --data " + LogPath("valid_small.csv") + " --mfs 1 --out " + out, &err), 2);
  EXPECT_NE(err.find("IdentifyOptions::mfs[0] = 1; must be >= 2"), std::string::npos) << err;
  std::ifstream written(out);
  EXPECT_FALSE(written.good()) << "no model file may be written on bad input";
}

}  // namespace
}  // namespace t3tune
