#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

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
  c.identity = {{"algorithm", "BOBYQA"}, {"seed", 7}};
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
  EvaluationRecord r = c.initial;
  r.start = 1;
  r.index_in_start = 4;
  r.cost = 1e300;
  c.starts = {{}, {r}};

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
  ASSERT_EQ(b.starts[1].size(), 1u);
  EXPECT_EQ(b.starts[1][0].start, 1);
  EXPECT_EQ(b.starts[1][0].index_in_start, 4);
  EXPECT_EQ(b.starts[1][0].cost, 1e300);
}

TEST(TuneCheckpoint, MalformedFilesGiveOneLineErrorsWithTheKey) {
  const std::string path = TempPath("bad.json");
  const auto expect_error = [&](const std::string& text, const std::string& fragment) {
    WriteFileAtomic(path, text);
    try {
      ReadCheckpoint(path);
      ADD_FAILURE() << "no error for " << text;
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(path), std::string::npos) << msg;
      EXPECT_NE(msg.find(fragment), std::string::npos) << msg;
      EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    }
  };
  expect_error("{\"format\": \"t3fls/1\"}", "format");
  expect_error("{\"format\": \"t3tune-checkpoint/1\", \"identity\": {}, \"elapsed_seconds\": 1}", "starts");
  expect_error("{\"format\": \"t3tune-checkpoint/1\", \"identity\": {}, \"elapsed_seconds\": 1, \"starts\": [[{}]]}",
               "starts[0][0].start");
  expect_error("{\"format\": \"t3tune-checkpoint/1\", \"identity\": {}, \"elapsed_seconds\": \"x\", \"starts\": []}",
               "elapsed_seconds");
  expect_error("{\"format\": ", ":1:");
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
