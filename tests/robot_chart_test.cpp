// The unicycle charts (dynamics/robot_chart.hpp) and the path references (dynamics/path_reference.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "t3tune/dynamics/builtin_plant.hpp"
#include "t3tune/dynamics/path_reference.hpp"
#include "t3tune/dynamics/robot_chart.hpp"

namespace t3tune {
namespace {

// pose -> z -> pose and (v, omega) -> u -> (v, omega), on random poses inside each chart's domain.
TEST(RobotChart, BothMapsRoundTrip) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> pos(-20.0, 20.0), vel(-3.0, 3.0), x_theta(-1.4, 1.4), any_theta(-3.1, 3.1);
  for (const RobotChart* chart : {&XChart(), &HeadingChart()}) {
    double worst_pose = 0.0, worst_input = 0.0;
    for (int k = 0; k < 2000; ++k) {
      const Pose p{pos(rng), pos(rng), chart == &XChart() ? x_theta(rng) : any_theta(rng)};
      double z[3];
      ASSERT_TRUE(chart->PoseToChained(p, z, nullptr));
      const Pose back = chart->ChainedToPose(z);
      worst_pose = std::max({worst_pose, std::fabs(back.x - p.x), std::fabs(back.y - p.y),
                             std::fabs(back.theta - p.theta)});
      const double v = vel(rng), omega = vel(rng);
      double u[2], v2, omega2;
      chart->UnicycleToChained(p, v, omega, u);
      chart->ChainedToUnicycle(z, u, &v2, &omega2);
      worst_input = std::max({worst_input, std::fabs(v2 - v), std::fabs(omega2 - omega)});
    }
    EXPECT_LT(worst_pose, 1e-12) << chart->Name();
    EXPECT_LT(worst_input, 1e-12) << chart->Name();
  }
  double z[3];
  std::string why;
  EXPECT_FALSE(XChart().PoseToChained({0.0, 0.0, 2.0}, z, &why));
  EXPECT_EQ(why, "theta outside the x-chart's domain |theta| < pi/2");
}

// The chained form maps unicycle motion onto z1' = u1, z2' = u2, z3' = z2 u1: integrate a unicycle with
// Euler-free exact steps (constant v, omega: arcs) and compare the chart's z' (central differences) with u.
TEST(RobotChart, ChartsTurnUnicycleMotionIntoTheChainedForm) {
  for (const RobotChart* chart : {&XChart(), &HeadingChart()}) {
    const double v = 1.3, omega = 0.4, h = 1e-4;
    auto pose_at = [&](double t) {  // an arc from (0.5, -0.2, 0.3)
      const double th = 0.3 + omega * t;
      return Pose{0.5 + v / omega * (std::sin(th) - std::sin(0.3)), -0.2 - v / omega * (std::cos(th) - std::cos(0.3)), th};
    };
    for (double t : {0.0, 0.7, 1.5}) {
      double zm[3], zp[3], z[3], u[2];
      ASSERT_TRUE(chart->PoseToChained(pose_at(t - h), zm, nullptr));
      ASSERT_TRUE(chart->PoseToChained(pose_at(t + h), zp, nullptr));
      ASSERT_TRUE(chart->PoseToChained(pose_at(t), z, nullptr));
      chart->UnicycleToChained(pose_at(t), v, omega, u);
      const double dz[3] = {(zp[0] - zm[0]) / (2 * h), (zp[1] - zm[1]) / (2 * h), (zp[2] - zm[2]) / (2 * h)};
      EXPECT_NEAR(dz[0], u[0], 1e-7) << chart->Name() << " t " << t;
      EXPECT_NEAR(dz[1], u[1], 1e-7) << chart->Name() << " t " << t;
      EXPECT_NEAR(dz[2], z[1] * u[0], 1e-7) << chart->Name() << " t " << t;
    }
  }
}

// d/dt of the sample's fields by Richardson-extrapolated central differences (error O(h^4) + rounding / h).
ReferenceSample Derivative(const ReferenceTrajectory& ref, double t) {
  const auto& plant = *CaseStudyPlant();
  auto diff = [&](double h) {
    const ReferenceSample a = ref.Sample(t - h, nullptr, plant), b = ref.Sample(t + h, nullptr, plant);
    ReferenceSample d;
    for (int i = 0; i < 3; ++i) d.zd[i] = (b.zd[i] - a.zd[i]) / (2 * h);
    for (int i = 0; i < 2; ++i) d.ud[i] = (b.ud[i] - a.ud[i]) / (2 * h);
    return d;
  };
  const double h = 1e-3;
  const ReferenceSample d1 = diff(h), d2 = diff(h / 2);
  ReferenceSample r;
  for (int i = 0; i < 3; ++i) r.zd[i] = (4 * d2.zd[i] - d1.zd[i]) / 3;
  for (int i = 0; i < 2; ++i) r.ud[i] = (4 * d2.ud[i] - d1.ud[i]) / 3;
  return r;
}

// Along the whole path: zd' from differences equals the sample's (zd1' = ud1, zd2' = ud2, zd3' = zd2 ud1, the
// kinematic chained form) and ud' equals the sample's ud_dot.
void ExpectConsistentAlongPath(const PathReference& ref, double t_final, double tolerance) {
  const auto& plant = *CaseStudyPlant();
  double worst_z3 = 0.0, worst = 0.0;
  for (double t = 0.01; t < t_final; t += 0.037) {
    const ReferenceSample r = ref.Sample(t, nullptr, plant);
    const ReferenceSample d = Derivative(ref, t);
    worst_z3 = std::max(worst_z3, std::fabs(d.zd[2] - r.zd[1] * r.ud[0]));
    worst = std::max({worst, std::fabs(d.zd[0] - r.ud[0]), std::fabs(d.zd[1] - r.ud[1]),
                      std::fabs(d.ud[0] - r.ud_dot[0]), std::fabs(d.ud[1] - r.ud_dot[1])});
    EXPECT_EQ(r.zd_dot[2], r.zd[1] * r.ud[0]);
  }
  EXPECT_LT(worst_z3, tolerance);
  EXPECT_LT(worst, tolerance);
}

TEST(PathReference, CircleInTheHeadingChartSatisfiesTheChainedForm) {
  const CirclePath circle(1.2, 2.5, 1.0, -0.5, 0.3, false);
  EXPECT_STREQ(circle.Chart().Name(), "heading");
  ExpectConsistentAlongPath(circle, 20.0, 1e-9);
  const CirclePath cw(0.8, 1.5, 0.0, 0.0, -1.0, true);
  ExpectConsistentAlongPath(cw, 20.0, 1e-9);
  // On the circle: the pose read back from zd lies at radius R about the centre.
  const ReferenceSample r = circle.Sample(3.0, nullptr, *CaseStudyPlant());
  const Pose p = circle.Chart().ChainedToPose(r.zd);
  EXPECT_NEAR(std::hypot(p.x - 1.0, p.y + 0.5), 2.5, 1e-12);
  EXPECT_NEAR(r.ud[0], 1.2 / 2.5, 1e-15);  // omega = v / R
}

TEST(PathReference, LaneChangeAndSinusoidInTheXChartSatisfyTheChainedForm) {
  const LaneChangePath lane(1.5, 2.0, 1.2, 6.0, 0.0, 0.0);
  EXPECT_STREQ(lane.Chart().Name(), "x");
  ExpectConsistentAlongPath(lane, 10.0, 1e-9);
  const SinusoidPath sine(1.0, 0.5, 4.0, -1.0, 0.2);
  ExpectConsistentAlongPath(sine, 10.0, 1e-9);
  const LinePath line(0.7, 0.4, 1.0, 2.0);
  ExpectConsistentAlongPath(line, 10.0, 1e-9);
  // The lane change ends `width` to the side.
  EXPECT_NEAR(lane.Sample(10.0, nullptr, *CaseStudyPlant()).zd[2], 2.0, 1e-3);
}

TEST(PathReference, SingularPathsAreFoundWithTheirTime) {
  // A line straight up (x' = 0) cannot be followed in the x-chart from t = 0.
  const LinePath up(1.0, M_PI / 2, 0.0, 0.0);
  EXPECT_EQ(up.FindSingularity(5.0, 0.01), 0.0);
  // A line in the heading chart has theta' = 0: singular everywhere.
  LinePath straight(1.0, 0.0, 0.0, 0.0);
  straight.SetChart(HeadingChart());
  EXPECT_EQ(straight.FindSingularity(5.0, 0.01), 0.0);
  // A circle in the x-chart: x' = v cos(phi) crosses 0 where the heading reaches pi/2, at t = (pi/2 - phi0) R / v.
  CirclePath circle(1.0, 2.0, 0.0, 0.0, 0.0, false);
  circle.SetChart(XChart());
  EXPECT_NEAR(circle.FindSingularity(10.0, 1e-3), M_PI / 2 * 2.0, 2e-3);
  EXPECT_LT(LaneChangePath(1.0, 1.0, 1.0, 5.0, 0, 0).FindSingularity(10.0, 0.01), 0.0);
}

// A graph y = x / 2 that counts how often it is evaluated.
class CountingGraph final : public GraphPath {
 public:
  CountingGraph() : GraphPath(1.0, 0.0, 0.0) {}
  nlohmann::json Describe() const override { return {{"kind", "counting"}}; }
  mutable long calls = 0;

 private:
  void Graph(double x, double* g) const override {
    ++calls;
    g[0] = 0.5 * x;
    g[1] = 0.5;
    g[2] = g[3] = 0.0;
  }
};

// The set-up check of a path whose ud1 does not depend on t costs the same for a 10 s and a 2 * 10^6 s horizon
// (1025 samples at most); in a chart where ud1 varies it scans every step.
TEST(PathReference, SingularityCheckOfAParametricPathDoesNotGrowWithTheHorizon) {
  CountingGraph graph;
  EXPECT_LT(graph.FindSingularity(10.0, 1e-2), 0.0);  // 1001 steps
  const long per_sample = graph.calls / 1001;
  EXPECT_EQ(graph.calls, 1001 * per_sample);
  for (double horizon : {20.0, 2e6, 2e9}) {
    graph.calls = 0;
    EXPECT_LT(graph.FindSingularity(horizon, 1e-2), 0.0);
    EXPECT_EQ(graph.calls, 1025 * per_sample) << horizon << " s";
  }
  graph.SetChart(HeadingChart());     // theta' = 0 for this straight graph: singular at once
  EXPECT_EQ(graph.FindSingularity(2e6, 1e-2), 0.0);
  // Where ud1 varies every step is scanned: the circle in the x-chart, found at its time whatever the horizon.
  CirclePath circle(1.0, 2.0, 0.0, 0.0, 0.0, false);
  circle.SetChart(XChart());
  EXPECT_NEAR(circle.FindSingularity(1e4, 1e-3), M_PI, 2e-3);
  // An overflowing constant shows in the bounded samples too: the third derivative -A k^3 cos(k x) of the
  // sinusoid is infinite at x = 0.
  EXPECT_EQ(SinusoidPath(1.0, 1e300, 1e-3, 0.0, 0.0).FindSingularity(2e6, 1e-2), 0.0);
}

// Samples of the lane change at 20 ms, through the table's spline: ud within 1e-3 of the formula's.
TEST(PathReference, TableOfLaneChangeSamplesGivesItsInputs) {
  const LaneChangePath lane(1.5, 2.0, 1.2, 6.0, 0.0, 0.0);
  std::vector<double> t, x, y;
  for (int k = 0; k <= 600; ++k) {
    const double tk = 0.02 * k;
    const PathPoint p = lane.Path(tk);
    t.push_back(tk);
    x.push_back(p.x[0]);
    y.push_back(p.y[0]);
  }
  const TablePath table(t, x, y, "lane.csv", "");
  EXPECT_STREQ(table.Chart().Name(), "x");
  EXPECT_EQ(table.EndTime(), 12.0);
  double worst = 0.0;
  for (double tt = 0.5; tt <= 11.5; tt += 0.013) {
    const ReferenceSample a = table.Sample(tt, nullptr, *CaseStudyPlant());
    const ReferenceSample b = lane.Sample(tt, nullptr, *CaseStudyPlant());
    worst = std::max({worst, std::fabs(a.ud[0] - b.ud[0]), std::fabs(a.ud[1] - b.ud[1])});
  }
  EXPECT_LT(worst, 1e-3);
  // The same samples of a circle choose the heading chart and keep theta continuous past pi.
  const CirclePath circle(1.0, 1.0, 0.0, 0.0, 0.0, false);
  std::vector<double> cx, cy;
  for (double tk : t) {
    const PathPoint p = circle.Path(tk);
    cx.push_back(p.x[0]);
    cy.push_back(p.y[0]);
  }
  const TablePath round(t, cx, cy, "circle.csv", "");
  EXPECT_STREQ(round.Chart().Name(), "heading");
  EXPECT_NEAR(round.Sample(10.0, nullptr, *CaseStudyPlant()).zd[0], 10.0, 1e-3);  // theta = omega t, unwrapped
}

}  // namespace
}  // namespace t3tune
