#include "t3tune/dynamics/robot_chart.hpp"

#include <cmath>

namespace t3tune {
namespace {

class XChartImpl final : public RobotChart {
 public:
  const char* Name() const override { return "x"; }
  bool PoseToChained(const Pose& p, double* z, std::string* why) const override {
    // theta modulo 2 pi into (-pi, pi]; the chart covers |theta| < pi/2.
    const double th = std::remainder(p.theta, 2.0 * M_PI);
    if (!(std::fabs(th) < 0.5 * M_PI)) {
      if (why != nullptr) *why = "theta outside the x-chart's domain |theta| < pi/2";
      return false;
    }
    z[0] = p.x;
    z[1] = std::tan(th);
    z[2] = p.y;
    return true;
  }
  Pose ChainedToPose(const double* z) const override { return {z[0], z[2], std::atan(z[1])}; }
  void UnicycleToChained(const Pose& p, double v, double omega, double* u) const override {
    const double c = std::cos(p.theta);
    u[0] = v * c;
    u[1] = omega / (c * c);
  }
  void ChainedToUnicycle(const double* z, const double* u, double* v, double* omega) const override {
    const double s = 1.0 + z[1] * z[1];  // 1 / cos^2(theta)
    *v = u[0] * std::sqrt(s);
    *omega = u[1] / s;
  }
  bool InDomain(const double* z) const override { return std::fabs(z[1]) < kMaxTan; }
  const char* DomainText() const override { return "|theta| < pi/2 (x-chart)"; }

 private:
  static constexpr double kMaxTan = 1000.0;  // tan(pi/2 - 1 mrad)
};

class HeadingChartImpl final : public RobotChart {
 public:
  const char* Name() const override { return "heading"; }
  bool PoseToChained(const Pose& p, double* z, std::string*) const override {
    const double c = std::cos(p.theta), s = std::sin(p.theta);
    z[0] = p.theta;
    z[1] = p.x * c + p.y * s;
    z[2] = p.x * s - p.y * c;
    return true;
  }
  Pose ChainedToPose(const double* z) const override {
    const double c = std::cos(z[0]), s = std::sin(z[0]);
    return {z[1] * c + z[2] * s, z[1] * s - z[2] * c, z[0]};
  }
  void UnicycleToChained(const Pose& p, double v, double omega, double* u) const override {
    const double z3 = p.x * std::sin(p.theta) - p.y * std::cos(p.theta);
    u[0] = omega;
    u[1] = v - z3 * omega;
  }
  void ChainedToUnicycle(const double* z, const double* u, double* v, double* omega) const override {
    *omega = u[0];
    *v = u[1] + z[2] * u[0];
  }
  bool InDomain(const double* z) const override { return std::isfinite(z[0]); }
  const char* DomainText() const override { return "finite theta (heading chart)"; }
};

}  // namespace

const RobotChart& XChart() {
  static const XChartImpl chart;
  return chart;
}

const RobotChart& HeadingChart() {
  static const HeadingChartImpl chart;
  return chart;
}

const RobotChart* ChartByName(const std::string& name) {
  if (name == XChart().Name()) return &XChart();
  if (name == HeadingChart().Name()) return &HeadingChart();
  return nullptr;
}

}  // namespace t3tune
