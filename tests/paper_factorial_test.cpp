// The paper preset's 2^5 factorial on the case study (docs/controller.md states these results). Which of the
// runs at the edge of the divergence bound cross it depends on the last bits: that is asserted in the
// documented build only (documented_build.hpp), what makes tracking bounded in every build.
#include <gtest/gtest.h>

#include <cstdio>
#include <set>
#include <string>

#include "documented_build.hpp"
#include "workflows/paper_factorial.hpp"

namespace t3tune {
namespace {

TEST(PaperFactorial, WhatMakesThePaperPresetDiverge) {
  const PaperFactorialResult r = RunPaperFactorial(Scenario(), 2);
  ASSERT_EQ(r.runs.size(), 32u);
  // Run 0 is the paper preset itself: it diverges at 2.32 s.
  EXPECT_EQ(PaperFactorialConfig(0).gains, MakeControllerConfig(ControllerPreset::kPaper).gains);
  EXPECT_TRUE(r.runs[0].diverged);
  EXPECT_NEAR(r.runs[0].diverged_time, 2.319, 0.002);
  // In every build: bounded tracking needs zeta' off (bit 0), u_op on both inputs (bit 1) and delta = 1 (bit 2),
  // whatever the anti-windup (bit 3) and s/m (bit 4): runs 7, 15, 23, 31 (tracking RMSE 2.20). Every other run
  // diverges or ends more than 10 times worse.
  std::set<int> finished, bounded;
  for (const PaperFactorialRun& run : r.runs) {
    if (run.diverged) continue;
    finished.insert(run.levels);
    if (run.tracking_rmse < 22.0) bounded.insert(run.levels);
  }
  EXPECT_EQ(bounded, (std::set<int>{7, 15, 23, 31}));
  for (int k : {7, 15, 23, 31}) EXPECT_NEAR(r.runs[static_cast<size_t>(k)].tracking_rmse, 2.20, 0.01) << k;
  const std::string not_documented = testing::WhyNotTheDocumentedBuild();
  if (!not_documented.empty()) {
    // The runs at the edge of the divergence bound cross it or not by the last bits (measured with the
    // evaluator's earlier, per-backend roundings: runs 10 and 24 finished with RMSE 28 and 663, or neither,
    // or run 10 with 1092).
    std::printf("which runs cross the divergence bound not compared: %s\n", not_documented.c_str());
    return;
  }
  // The documented build: run 10 does not cross the divergence bound but ends with a tracking RMSE above
  // 1000, and s/m changes the outcome of one pair of runs only (10 vs 26).
  EXPECT_EQ(r.Diverged(), 27);
  EXPECT_EQ(finished, (std::set<int>{7, 10, 15, 23, 31}));
  EXPECT_GT(r.runs[10].tracking_rmse, 1000.0);
  int flips = 0;
  for (int k = 0; k < 16; ++k) flips += r.runs[static_cast<size_t>(k)].diverged != r.runs[static_cast<size_t>(k + 16)].diverged;
  EXPECT_EQ(flips, 1);
}

}  // namespace
}  // namespace t3tune
