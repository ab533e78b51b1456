#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "t3tune/tune/variable_scaling.hpp"

namespace t3tune {
namespace {

TEST(TuneVariableScaling, LinearAndLogMaps) {
  const TuningVariable lin{"k", -2.0, 6.0, 0.0, false};
  EXPECT_EQ(FromUnit(lin, 0.0), -2.0);
  EXPECT_EQ(FromUnit(lin, 0.25), 0.0);
  EXPECT_EQ(FromUnit(lin, 1.0), 6.0);
  EXPECT_EQ(ToUnit(lin, 4.0), 0.75);
  const TuningVariable lg{"eta", 1e-3, 1e1, 0.1, true};
  // A quarter of the four decades above 1e-3 is 1e-2; the midpoint is the geometric mean 1e-1.
  EXPECT_NEAR(FromUnit(lg, 0.25), 1e-2, 1e-17);
  EXPECT_NEAR(FromUnit(lg, 0.5), 1e-1, 1e-16);
  EXPECT_NEAR(ToUnit(lg, 1.0), 0.75, 1e-15);
  // Bounds are hit exactly despite exp/log rounding, and out-of-range inputs clamp.
  EXPECT_EQ(FromUnit(lg, 0.0), 1e-3);
  EXPECT_EQ(FromUnit(lg, 1.0), 1e1);
  EXPECT_EQ(ToUnit(lg, 1e5), 1.0);
  EXPECT_EQ(ToUnit(lin, -10.0), 0.0);
}

TEST(TuneVariableScaling, RoundTripsAndVectorForms) {
  const std::vector<TuningVariable> vars = {{"a", 0.5, 3.0, 1.0, false}, {"b", 0.01, 100.0, 2.0, true}};
  const std::vector<double> x = {1.7, 0.37};
  const std::vector<double> back = ToVariables(vars, ToUnits(vars, x));
  EXPECT_NEAR(back[0], 1.7, 1e-15);
  EXPECT_NEAR(back[1], 0.37, 1e-15);
}

TEST(TuneVariableScaling, ValidationNamesTheVariable) {
  std::string why;
  EXPECT_TRUE(IsValidVariable({"a", 0.0, 1.0, 0.5, false}, &why));
  EXPECT_FALSE(IsValidVariable({"eta", 2.0, 1.0, 1.5, false}, &why));
  EXPECT_EQ(why, "variable 'eta': lower = 2 >= upper = 1");
  EXPECT_FALSE(IsValidVariable({"eta", 1.0, 1.0, 1.0, false}, &why));
  EXPECT_FALSE(IsValidVariable({"q0", 0.0, 10.0, 1.0, true}, &why));
  EXPECT_EQ(why, "variable 'q0': log scale needs lower > 0, got 0");
  EXPECT_FALSE(IsValidVariable({"k", 0.0, 1.0, 2.0, false}, &why));
  EXPECT_EQ(why, "variable 'k': initial = 2 outside [0, 1]");
  EXPECT_FALSE(IsValidVariable({"k", 0.0, std::numeric_limits<double>::infinity(), 0.5, false}, &why));
  EXPECT_FALSE(IsValidVariable({"k", std::nan(""), 1.0, 0.5, false}, &why));
  EXPECT_FALSE(IsValidVariable({"", 0.0, 1.0, 0.5, false}, &why));
}

}  // namespace
}  // namespace t3tune
