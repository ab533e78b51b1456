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

  const std::string path = TempPath("roundtrip.json");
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

// A well-formed checkpoint of a 2-variable, 2-scenario run with the initial point and one start of 2 records.
nlohmann::json ValidCheckpointJson() {
  TuneCheckpoint c;
  c.identity = {{"variables", {{{"name", "k1"}, {"lower", 0.5}, {"upper", 4.0}}, {{"name", "k2"}, {"lower", 0.0}, {"upper", 1.0}}}},
                {"num_scenarios", 2}};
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
  return CheckpointToJson(c);
}

TEST(TuneCheckpoint, MalformedFilesGiveOneLineErrorsWithTheKey) {
  const std::string path = TempPath("bad.json");
  ASSERT_NO_THROW(CheckpointFromJson(ValidCheckpointJson(), path));
  // (what to change, the key the one-line message must name). Each document is re-signed, so the check named
  // is the one that fires; the checksum itself has its own test below.
  const std::vector<std::pair<std::function<void(nlohmann::json&)>, std::string>> cases = {
      {[](nlohmann::json& j) { j["format"] = "t3fls/1"; }, "format"},
      {[](nlohmann::json& j) { j["format"] = "t3tune-checkpoint/1"; }, "format"},
      {[](nlohmann::json& j) { j["format"] = 2; }, "format"},
      {[](nlohmann::json& j) { j.erase("starts"); }, "starts: missing"},
      {[](nlohmann::json& j) { j["starts"] = {{nlohmann::json::object()}}; }, "starts[0][0].start"},
      {[](nlohmann::json& j) { j["starts"] = 3; }, "starts: expected an array"},
      {[](nlohmann::json& j) { j["starts"][0] = "x"; }, "starts[0]: expected an array"},
      {[](nlohmann::json& j) { j["elapsed_seconds"] = "x"; }, "elapsed_seconds"},
      {[](nlohmann::json& j) { j["identity"].erase("variables"); }, "identity.variables: missing"},
      {[](nlohmann::json& j) { j["identity"]["variables"] = nlohmann::json::array(); }, "identity.variables"},
      {[](nlohmann::json& j) { j["identity"]["num_scenarios"] = 0; }, "identity.num_scenarios"},
      {[](nlohmann::json& j) { j["identity"]["variables"][0]["lower"] = 9.0; }, "identity.variables[0].lower"},
      {[](nlohmann::json& j) { j["starts"][0][1]["scenario_costs"] = {1.5}; },
       "starts[0][1].scenario_costs: expected 2 entries (one per scenario), got 1"},
      {[](nlohmann::json& j) { j["initial"]["outcomes"].erase(1); }, "initial.outcomes: expected 2 entries"},
      {[](nlohmann::json& j) { j["initial"]["x"] = {1.0, 0.5, 0.5}; }, "initial.x: expected 2 entries (one per variable)"},
      {[](nlohmann::json& j) { j["starts"][0][0]["u"] = {0.25}; }, "starts[0][0].u: expected 2 entries"},
      {[](nlohmann::json& j) { j["initial"]["cost"] = nullptr; }, "initial.cost: expected a finite number"},
      {[](nlohmann::json& j) { j["starts"][0][0]["cost"] = "low"; }, "starts[0][0].cost: expected a number"},
      {[](nlohmann::json& j) { j["starts"][0][0]["scenario_costs"][1] = nullptr; }, "starts[0][0].scenario_costs[1]"},
      {[](nlohmann::json& j) { j["starts"][0][0]["x"][0] = 40.0; },
       "starts[0][0].x[0]: 40 outside the variable's bounds [0.5, 4]"},
      {[](nlohmann::json& j) { j["starts"][0][1]["index"] = 7; }, "starts[0][1].index: expected 1"},
      {[](nlohmann::json& j) { j["starts"][0][0]["start"] = 3; }, "starts[0][0].start: expected 0"},
      {[](nlohmann::json& j) { j["initial"]["num_diverged"] = 0; }, "initial.num_diverged: expected 1"},
      {[](nlohmann::json& j) { j["initial"]["outcomes"][0]["diverged"] = "no"; }, "initial.outcomes[0].diverged"},
      {[](nlohmann::json& j) { j["initial"]["outcomes"][0]["terms"] = 1; }, "initial.outcomes[0].terms"},
      {[](nlohmann::json& j) { j["initial"]["start"] = 1.5; }, "initial.start: expected an integer"},
  };
  for (size_t k = 0; k < cases.size(); ++k) {
    nlohmann::json j = ValidCheckpointJson();
    cases[k].first(j);
    j["checksum"] = CheckpointChecksum(j);
    WriteFileAtomic(path, j.dump(1));
    try {
      ReadCheckpoint(path);
      ADD_FAILURE() << "case " << k << ": no error";
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind(path + ": ", 0), 0u) << "case " << k << ": " << msg;
      EXPECT_NE(msg.find(cases[k].second), std::string::npos) << "case " << k << ": " << msg;
      EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    }
  }
  std::remove(path.c_str());
}

// Any edit without re-signing (a cost changed by hand, a byte flipped) is refused by the checksum; a syntax
// error names the line.
TEST(TuneCheckpoint, EditedOrDamagedFilesAreRefusedByTheChecksum) {
  const std::string path = TempPath("edited.json");
  const std::vector<std::pair<std::function<void(nlohmann::json&)>, std::string>> edits = {
      {[](nlohmann::json& j) { j["starts"][0][1]["cost"] = -5.0; }, "checksum: does not match"},
      {[](nlohmann::json& j) { j["elapsed_seconds"] = 4.0; }, "checksum: does not match"},
      {[](nlohmann::json& j) { j["checksum"] = "fnv1a64:0000000000000000"; }, "checksum: does not match"},
      {[](nlohmann::json& j) { j["checksum"] = 12; }, "checksum: does not match"},
      {[](nlohmann::json& j) { j.erase("checksum"); }, "checksum: missing"},
  };
  for (const auto& [edit, fragment] : edits) {
    nlohmann::json j = ValidCheckpointJson();
    edit(j);
    WriteFileAtomic(path, j.dump(1));
    try {
      ReadCheckpoint(path);
      ADD_FAILURE() << "no error for " << fragment;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  }
  // The sum is of the content, not of the layout: re-indented, the file still reads.
  WriteFileAtomic(path, ValidCheckpointJson().dump(7));
  EXPECT_NO_THROW(ReadCheckpoint(path));
  WriteFileAtomic(path, "{\"format\": ");
  try {
    ReadCheckpoint(path);
    ADD_FAILURE() << "no error for a truncated file";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":1:"), std::string::npos) << e.what();
  }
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
