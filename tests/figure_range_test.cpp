// Axis limits of the figures: the data range padded by kFigureMargin on each side (so no curve runs along the
// frame), in log space for log axes, and a panel's y range taken only over its x window (the zoom panels).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "workflows/figure.hpp"

namespace t3tune {
namespace {

TEST(FigureRange, LinearRangeIsPaddedBySixPercentOfTheSpan) {
  // span 20, margin 0.06 * 20 = 1.2 on each side; non-finite values are ignored.
  const auto r = PaddedRange({-10.0, 3.0, 10.0, std::numeric_limits<double>::quiet_NaN()}, false);
  EXPECT_DOUBLE_EQ(r.first, -11.2);
  EXPECT_DOUBLE_EQ(r.second, 11.2);
}

TEST(FigureRange, LogRangeIsPaddedInDecades) {
  // log10 span 2 (1 .. 100), padded by 0.12 decades; the non-positive value is ignored.
  const auto r = PaddedRange({1.0, 100.0, 0.0, -5.0}, true);
  EXPECT_NEAR(r.first, std::pow(10.0, -0.12), 1e-12);
  EXPECT_NEAR(r.second, std::pow(10.0, 2.12), 1e-12);
}

TEST(FigureRange, ConstantDataGetsAVisibleRange) {
  const auto r = PaddedRange({-10.0, -10.0}, false);  // u saturated at -10 all the time
  EXPECT_LT(r.first, -10.0);
  EXPECT_GT(r.second, -10.0);
}

TEST(FigureRange, PanelYRangeCoversOnlyItsXWindowAndTheErrorBars) {
  FigurePanel p{"p", "t [s]", "y [m]", {}};
  FigureSeries s{"s", {0.0, 0.5, 1.0, 2.0}, {-100.0, 1.0, 2.0, 3.0}};
  s.y_low = {-100.0, 0.0, 2.0, 3.0};
  s.y_high = {-100.0, 1.0, 4.0, 3.0};
  p.series.push_back(s);
  // Over t in [0.5, 1]: values 1, 2 and bars down to 0 and up to 4: span 4, padded by 0.24.
  const auto r = PanelYRange(p, {0.5, 1.0});
  EXPECT_DOUBLE_EQ(r.first, -0.24);
  EXPECT_DOUBLE_EQ(r.second, 4.24);
  p.y_range = std::make_pair(-1.0, 1.0);  // an explicit range wins
  EXPECT_EQ(PanelYRange(p, {0.0, 2.0}), std::make_pair(-1.0, 1.0));
}

TEST(FigureRange, TimeAxesStartAtTheDataWhilePointSetsArePadded) {
  FigurePanel lines{"p", "t [s]", "y", {{"s", {0.0, 10.0}, {1.0, 2.0}}}};
  EXPECT_EQ(PanelXRange(lines), std::make_pair(0.0, 10.0));
  FigurePanel points = lines;
  points.series[0].points = true;
  EXPECT_DOUBLE_EQ(PanelXRange(points).first, -0.6);
  EXPECT_DOUBLE_EQ(PanelXRange(points).second, 10.6);
}

}  // namespace
}  // namespace t3tune
