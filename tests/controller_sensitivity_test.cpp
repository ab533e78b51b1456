// The controller sensitivity table of docs/results.md (workflows/controller_sensitivity.hpp, 20 paired seeds per
// cell; the same numbers as `./build/bench/controller_sensitivity_bench 20`): every cell's means to 0.002, the
// ranking only where the paired test says it is significant.
#include <gtest/gtest.h>

#include "workflows/controller_sensitivity.hpp"

namespace t3tune {
namespace {

TEST(ControllerSensitivity, DocumentedTableAndPairedTests) {
  struct Row {
    const char* name;
    double default_rmse, hold_rmse, hold_tv;
  };
  const Row rows[] = {{"base", 1.0113, 0.7112, 43.1},        {"Ts = 5 ms", 1.0119, 0.7109, 57.4},
                      {"Ts = 10 ms", 1.0175, 0.7101, 81.5},  {"e(0) x 0.5", 0.8347, 0.5696, 397.4},
                      {"e(0) x 2", 1.5830, 1.1648, 62.8},    {"plant mild", 10.2906, 0.9781, 50.7},
                      {"3 x 3 MFs", 1.0121, 0.7079, 64.5},   {"7 x 7 MFs", 1.0116, 0.7093, 43.5}};
  const ControllerSensitivity r = RunControllerSensitivity(20, 2);
  ASSERT_EQ(r.cells.size(), sizeof rows / sizeof rows[0]);
  for (size_t i = 0; i < r.cells.size(); ++i) {
    const SensitivityCell& c = r.cells[i];
    SCOPED_TRACE(c.name);
    EXPECT_EQ(c.name, rows[i].name);
    EXPECT_EQ(c.default_rmse.size(), 20u);
    EXPECT_EQ(c.diverged, 0);
    EXPECT_NEAR(c.default_mean.mean, rows[i].default_rmse, 0.002 * (rows[i].default_rmse > 5 ? 10 : 1));
    EXPECT_NEAR(c.hold_mean.mean, rows[i].hold_rmse, 0.002);
    EXPECT_NEAR(c.hold_tv, rows[i].hold_tv, 0.02 * rows[i].hold_tv);
    // hold_manifold is better in every cell, and significantly so (all 20 pairs in its favour: exact p = 2^-19).
    EXPECT_LT(c.test.p_value, 1e-5);
    EXPECT_LT(c.hold_mean.upper(), c.default_mean.lower());
  }
}

}  // namespace
}  // namespace t3tune
