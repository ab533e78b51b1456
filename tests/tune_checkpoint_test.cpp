#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
#include <utility>
#include <vector>

#include "t3tune/core/atomic_file.hpp"
#include "t3tune/core/input_error.hpp"
#include "t3tune/tune/tune_checkpoint.hpp"

namespace t3tune {
namespace {

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("t3tune_checkpoint_test_" + std::to_string(::getpid()) + "_" + name)).string();
}

TEST(TuneCheckpoint, RoundTripsEveryDoubleBitForBit) {
  TuneCheckpoint c;
  c.identity = {{"algorithm", "BOBYQA"},
                {"seed", 7},
                {"variables", {{{"name", "k1"}, {"lower", 0.0}, {"upper", 2.0}}, {{"name", "k2"}, {"lower", 0.0}, {"upper", 1.0}}}},
                {"num_scenarios", 1}};
  c.elapsed_seconds = 12.345678901234567;
  c.has_initial = true;
  c.initial.u = {0.1, 1.0 / 3.0};
  c.initial.x = {std::nextafter(1.0, 2.0), 5e-324};  // an ulp above 1 and the smallest subnormal
  c.initial.cost = 0.1 + 0.2;
  c.initial.scenario_costs = {0.1 + 0.2};
  ScenarioOutcome o;
  o.cost = std::numeric_limits<double>::quiet_NaN();
  o.diverged = true;
  o.progress = 0.625;
  o.terms = {std::numeric_limits<double>::infinity(), 2.5};
  c.initial.outcomes = {o};
  c.initial.num_diverged = 1;
  c.starts = {{}, {}};
  for (int k = 0; k < 5; ++k) {
    EvaluationRecord r = c.initial;
    r.start = 1;
    r.index_in_start = k;
    r.cost = k == 4 ? 1e300 : 1.0 + k;
    c.starts[1].push_back(r);
  }

  const std::string path = TempPath("roundtrip.jsonl");
  WriteCheckpoint(path, c);
  const TuneCheckpoint b = ReadCheckpoint(path);
  std::remove(path.c_str());
  EXPECT_EQ(b.identity, c.identity);
  EXPECT_EQ(b.elapsed_seconds, c.elapsed_seconds);
  ASSERT_TRUE(b.has_initial);
  EXPECT_EQ(b.initial.u, c.initial.u);
  EXPECT_EQ(b.initial.x, c.initial.x);
  EXPECT_EQ(b.initial.cost, 0.1 + 0.2);
  ASSERT_EQ(b.initial.outcomes.size(), 1u);
  EXPECT_TRUE(std::isnan(b.initial.outcomes[0].cost));  // null in the file
  EXPECT_TRUE(b.initial.outcomes[0].diverged);
  EXPECT_EQ(b.initial.outcomes[0].progress, 0.625);
  EXPECT_TRUE(std::isnan(b.initial.outcomes[0].terms[0]));  // infinity is not JSON: stored as null
  EXPECT_EQ(b.initial.outcomes[0].terms[1], 2.5);
  ASSERT_EQ(b.starts.size(), 2u);
  EXPECT_TRUE(b.starts[0].empty());
  ASSERT_EQ(b.starts[1].size(), 5u);
  EXPECT_EQ(b.starts[1][4].start, 1);
  EXPECT_EQ(b.starts[1][4].index_in_start, 4);
  EXPECT_EQ(b.starts[1][4].cost, 1e300);
}

// A well-formed checkpoint of a 2-variable, 2-scenario run with the initial point and one start of 2 records:
// line 0 the header, 1 the initial record, 2 and 3 start 0's.
TuneCheckpoint ValidCheckpoint() {
  TuneCheckpoint c;
  c.identity = {{"variables", {{{"name", "k1"}, {"lower", 0.5}, {"upper", 4.0}}, {{"name", "k2"}, {"lower", 0.0}, {"upper", 1.0}}}},
                {"num_scenarios", 2},
                {"num_starts", 2}};
  c.elapsed_seconds = 3.0;
  c.has_initial = true;
  ScenarioOutcome ok;
  ok.cost = 1.5;
  ok.terms = {1.0, 0.5};
  ScenarioOutcome bad = ok;
  bad.diverged = true;
  c.initial.u = {0.25, 0.5};
  c.initial.x = {1.0, 0.5};
  c.initial.outcomes = {ok, bad};
  c.initial.scenario_costs = {1.5, 100.0};
  c.initial.num_diverged = 1;
  c.initial.cost = 50.75;
  EvaluationRecord r = c.initial;
  r.start = 0;
  c.starts = {{r, r}};
  c.starts[0][1].index_in_start = 1;
  return c;
}

std::vector<nlohmann::json> ValidLines() { return CheckpointLines(ValidCheckpoint()); }

TEST(TuneCheckpoint, MalformedFilesGiveOneLineErrorsWithTheLineAndKey) {
  const std::string path = TempPath("bad.jsonl");
  ASSERT_NO_THROW(ParseCheckpoint(SealCheckpointLines(ValidLines()), path));
  using Lines = std::vector<nlohmann::json>;
  // (what to change, the "LINE: key" the one-line message must name). Each stream is re-signed, so the check
  // named is the one that fires; the checksums have their own test below.
  const std::vector<std::pair<std::function<void(Lines&)>, std::string>> cases = {
      {[](Lines& l) { l[0]["format"] = "t3fls/1"; }, ":1: format"},
      {[](Lines& l) { l[0]["format"] = "t3tune-checkpoint/2"; }, ":1: format"},
      {[](Lines& l) { l[0]["format"] = 2; }, ":1: format"},
      {[](Lines& l) { l[0]["extra"] = 1; }, ":1: extra"},
      // a fuzz finding (tests/fuzz/corpus/checkpoint/header_without_identity.jsonl): was an internal error
      {[](Lines& l) { l[0].erase("identity"); }, ":1: identity: missing"},
      {[](Lines& l) { l[0]["identity"].erase("variables"); }, ":1: identity.variables: missing"},
      {[](Lines& l) { l[0]["identity"]["variables"] = nlohmann::json::array(); }, ":1: identity.variables"},
      {[](Lines& l) { l[0]["identity"]["num_scenarios"] = 0; }, ":1: identity.num_scenarios"},
      {[](Lines& l) { l[0]["identity"]["variables"][0]["lower"] = 9.0; }, ":1: identity.variables[0].lower"},
      {[](Lines& l) { l[2]["elapsed_seconds"] = "x"; }, ":3: elapsed_seconds"},
      {[](Lines& l) { l[2].erase("elapsed_seconds"); }, ":3: elapsed_seconds: missing"},
      {[](Lines& l) { l[2]["record"] = nlohmann::json::object(); }, ":3: record.start"},
      {[](Lines& l) { l[3]["record"]["scenario_costs"] = {1.5}; },
       ":4: record.scenario_costs: expected 2 entries (one per scenario), got 1"},
      {[](Lines& l) { l[1]["record"]["outcomes"].erase(1); }, ":2: record.outcomes: expected 2 entries"},
      {[](Lines& l) { l[1]["record"]["x"] = {1.0, 0.5, 0.5}; }, ":2: record.x: expected 2 entries (one per variable)"},
      {[](Lines& l) { l[2]["record"]["u"] = {0.25}; }, ":3: record.u: expected 2 entries"},
      {[](Lines& l) { l[1]["record"]["cost"] = nullptr; }, ":2: record.cost: expected a finite number"},
      {[](Lines& l) { l[2]["record"]["cost"] = "low"; }, ":3: record.cost: expected a number"},
      {[](Lines& l) { l[2]["record"]["scenario_costs"][1] = nullptr; }, ":3: record.scenario_costs[1]"},
      {[](Lines& l) { l[2]["record"]["x"][0] = 40.0; }, ":3: record.x[0]: 40 outside the variable's bounds [0.5, 4]"},
      {[](Lines& l) { l[3]["record"]["index"] = 7; }, ":4: record.index: expected 1"},
      {[](Lines& l) { std::swap(l[2], l[3]); }, ":3: record.index: expected 0"},
      {[](Lines& l) { l[2]["record"]["start"] = 2; }, ":3: record.start"},  // num_starts is 2
      // a fuzz finding (corpus/checkpoint/start_without_num_starts.jsonl): allocated per start up to the index
      {[](Lines& l) { l[0]["identity"].erase("num_starts"); l[2]["record"]["start"] = 133333333; },
       ":3: record.start: expected an integer in [-1, 9999], got 133333333"},
      {[](Lines& l) { l[0]["identity"]["num_starts"] = 10001; }, ":1: identity.num_starts"},
      {[](Lines& l) { l[3]["record"]["start"] = -1; }, ":4: record.start: the initial record (-1) must come first"},
      {[](Lines& l) { l.erase(l.begin() + 1); }, ":2: record.start: a start's record before the initial one"},
      {[](Lines& l) { l[1]["record"]["num_diverged"] = 0; }, ":2: record.num_diverged: expected 1"},
      {[](Lines& l) { l[1]["record"]["outcomes"][0]["diverged"] = "no"; }, ":2: record.outcomes[0].diverged"},
      {[](Lines& l) { l[1]["record"]["outcomes"][0]["terms"] = 1; }, ":2: record.outcomes[0].terms"},
      {[](Lines& l) { l[1]["record"]["start"] = 1.5; }, ":2: record.start: expected an integer"},
  };
  for (size_t k = 0; k < cases.size(); ++k) {
    Lines lines = ValidLines();
    cases[k].first(lines);
    WriteFileAtomic(path, SealCheckpointLines(lines));
    try {
      ReadCheckpoint(path);
      ADD_FAILURE() << "case " << k << ": no error";
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind(path + ":", 0), 0u) << "case " << k << ": " << msg;
      EXPECT_NE(msg.find(cases[k].second), std::string::npos) << "case " << k << ": " << msg;
      EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    }
  }
  std::remove(path.c_str());
}

// Any edit without re-signing (a cost changed by hand, a record removed, moved or taken from another run's
// file) breaks a chained sum and is refused naming the line; a complete line that is not JSON too.
TEST(TuneCheckpoint, EditedOrSplicedFilesAreRefusedByTheChainedChecksums) {
  const std::string path = TempPath("edited.jsonl");
  const std::string valid = SealCheckpointLines(ValidLines());
  std::vector<std::string> line_text;
  for (size_t pos = 0; pos < valid.size();) {
    const size_t end = valid.find('\n', pos);
    line_text.push_back(valid.substr(pos, end + 1 - pos));
    pos = end + 1;
  }
  ASSERT_EQ(line_text.size(), 4u);
  TuneCheckpoint other_run = ValidCheckpoint();
  other_run.identity["seed"] = 2;
  const std::string other = SealCheckpointLines(CheckpointLines(other_run));
  const std::string other_last = other.substr(other.rfind('\n', other.size() - 2) + 1);
  const auto edited = [&](size_t line, const std::function<void(nlohmann::json&)>& edit) {
    nlohmann::json j = nlohmann::json::parse(line_text[line]);
    edit(j);
    std::string text;
    for (size_t k = 0; k < line_text.size(); ++k) text += k == line ? j.dump() + "\n" : line_text[k];
    return text;
  };
  const std::vector<std::pair<std::string, std::string>> cases = {
      {edited(3, [](nlohmann::json& j) { j["record"]["cost"] = -5.0; }), ":4: checksum: does not match"},
      {edited(1, [](nlohmann::json& j) { j["elapsed_seconds"] = 4.0; }), ":2: checksum: does not match"},
      {edited(0, [](nlohmann::json& j) { j["identity"]["seed"] = 3; }), ":1: checksum: does not match"},
      {edited(2, [](nlohmann::json& j) { j["checksum"] = "fnv1a64:0000000000000000"; }), ":3: checksum: does not match"},
      {edited(2, [](nlohmann::json& j) { j["checksum"] = 12; }), ":3: checksum: does not match"},
      {edited(2, [](nlohmann::json& j) { j.erase("checksum"); }), ":3: checksum: missing"},
      {line_text[0] + line_text[1] + line_text[3], ":3: checksum: does not match"},                // removed
      {line_text[0] + line_text[1] + line_text[2] + line_text[3] + line_text[3], ":5: checksum"},  // repeated
      {line_text[0] + line_text[1] + line_text[2] + other_last, ":4: checksum: does not match"},   // spliced
      {line_text[0] + "{\"checksum\": \n" + line_text[2], ":2: not valid JSON"},
      {line_text[0] + "3\n", ":2: expected an object (one per line)"},
      {"", ": empty"},
      {"{\"format\": ", ":1: incomplete header"},
  };
  for (const auto& [text, fragment] : cases) {
    WriteFileAtomic(path, text);
    try {
      ReadCheckpoint(path);
      ADD_FAILURE() << "no error for " << fragment;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path + fragment), std::string::npos) << fragment << ": " << e.what();
    }
  }
  std::remove(path.c_str());
}

// A kill while appending leaves the last line without its '\n': that record was never acknowledged, so it is
// dropped (whatever its bytes), the rest reads, and an appender continuing the file cuts it off first.
TEST(TuneCheckpoint, TornLastRecordIsDroppedAndCutOffBeforeTheNextAppend) {
  const std::string path = TempPath("torn.jsonl");
  const TuneCheckpoint c = ValidCheckpoint();
  const std::string valid = SealCheckpointLines(CheckpointLines(c));
  const std::string last = valid.substr(valid.rfind('\n', valid.size() - 2) + 1);
  for (const size_t keep : {size_t{1}, last.size() / 2, last.size() - 1}) {  // a byte, half, all but the '\n'
    WriteFileAtomic(path, valid + last.substr(0, keep));
    const TuneCheckpoint read = ReadCheckpoint(path);
    EXPECT_TRUE(read.dropped_torn_record);
    EXPECT_EQ(read.valid_bytes, valid.size());
    ASSERT_EQ(read.starts.size(), 1u);
    EXPECT_EQ(read.starts[0].size(), 2u);

    CheckpointAppender appender;
    appender.Continue(path, read);
    EvaluationRecord next = c.starts[0][1];
    next.index_in_start = 2;
    appender.Add(next, 5.0);
    appender.Flush(5.0, false);
    const TuneCheckpoint after = ReadCheckpoint(path);
    EXPECT_FALSE(after.dropped_torn_record);
    ASSERT_EQ(after.starts[0].size(), 3u);
    EXPECT_EQ(after.starts[0][2].index_in_start, 2);
    EXPECT_EQ(after.elapsed_seconds, 5.0);
    EXPECT_EQ(ReadFileToString(path).substr(0, valid.size()), valid);  // the old lines untouched
  }
  std::remove(path.c_str());
}

// The point of the stream: checkpointing evaluation k appends its own line and nothing else, so the bytes written
// per evaluation do not grow with k. Records of one shape differ only in their index's digits.
TEST(TuneCheckpoint, BytesAppendedPerEvaluationDoNotGrowWithTheEvaluationCount) {
  const std::string path = TempPath("growth.jsonl");
  std::remove(path.c_str());
  const TuneCheckpoint c = ValidCheckpoint();
  CheckpointAppender appender;
  appender.StartNew(path, c.identity);
  appender.Add(c.initial, 1.0);
  appender.Flush(1.0, false);
  EXPECT_EQ(appender.bytes_written(), std::filesystem::file_size(path));
  std::vector<std::uintmax_t> per_evaluation;
  for (int k = 0; k < 1000; ++k) {
    EvaluationRecord r = c.starts[0][0];
    r.index_in_start = k;
    const std::uintmax_t before = std::filesystem::file_size(path);
    appender.Add(r, 1.0);
    appender.Flush(1.0, false);
    per_evaluation.push_back(std::filesystem::file_size(path) - before);
    EXPECT_EQ(appender.bytes_written(), std::filesystem::file_size(path));
  }
  const auto digits = [](int k) { return static_cast<std::uintmax_t>(std::to_string(k).size()); };
  for (int k = 0; k < 1000; ++k) {
    EXPECT_EQ(per_evaluation[static_cast<size_t>(k)] - digits(k), per_evaluation[0] - digits(0)) << "evaluation " << k;
  }
  const TuneCheckpoint read = ReadCheckpoint(path);
  ASSERT_EQ(read.starts.size(), 1u);
  EXPECT_EQ(read.starts[0].size(), 1000u);
  std::remove(path.c_str());
}

TEST(TuneCheckpoint, IdentityDifferenceNamesTheKey) {
  const nlohmann::json a = {{"algorithm", "BOBYQA"}, {"seed", 1}, {"variables", {1, 2}}};
  nlohmann::json b = a;
  EXPECT_EQ(FirstIdentityDifference(a, b), "");
  b["seed"] = 2;
  EXPECT_EQ(FirstIdentityDifference(a, b), "seed");
  b = a;
  b["extra"] = true;
  EXPECT_EQ(FirstIdentityDifference(a, b), "extra");
  b = a;
  b.erase("variables");
  EXPECT_EQ(FirstIdentityDifference(a, b), "variables");
}

}  // namespace
}  // namespace t3tune
