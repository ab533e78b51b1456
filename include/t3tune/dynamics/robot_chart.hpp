// The two standard charts between a unicycle (differential-drive robot) and the chained form
// z1' = u1, z2' = u2, z3' = z2 u1:
//
//   unicycle:  x' = v cos(theta),  y' = v sin(theta),  theta' = omega          (x, y [m], theta [rad], v [m/s],
//                                                                                omega [rad/s])
//   x-chart:   z1 = x, z2 = tan(theta), z3 = y,  u1 = v cos(theta), u2 = omega / cos^2(theta)
//              valid for |theta| < pi/2: for paths that advance in x (line, lane change, sinusoid)
//   heading:   z1 = theta, z2 = x cos(theta) + y sin(theta), z3 = x sin(theta) - y cos(theta),
//              u1 = omega, u2 = v - z3 omega:  valid everywhere; for paths that keep turning (circle)
//
// The chained form needs u1 away from 0 along a reference, so a path needs the chart in which it advances.
#pragma once

#include <string>

namespace t3tune {

struct Pose {
  double x = 0.0, y = 0.0, theta = 0.0;
};

class RobotChart {
 public:
  virtual ~RobotChart() = default;
  virtual const char* Name() const = 0;  // "x" or "heading"
  // false (and *why) where the pose is outside the chart's domain.
  virtual bool PoseToChained(const Pose& p, double* z, std::string* why) const = 0;
  virtual Pose ChainedToPose(const double* z) const = 0;
  virtual void UnicycleToChained(const Pose& p, double v, double omega, double* u) const = 0;
  virtual void ChainedToUnicycle(const double* z, const double* u, double* v, double* omega) const = 0;
  // Whether z lies where the chart maps back to a pose with margin (x-chart: |theta| < pi/2 - 1 mrad).
  virtual bool InDomain(const double* z) const = 0;
  virtual const char* DomainText() const = 0;  // for the diverged reason, e.g. "|theta| < pi/2"
};

const RobotChart& XChart();
const RobotChart& HeadingChart();
// "x" or "heading"; nullptr for any other name.
const RobotChart* ChartByName(const std::string& name);

}  // namespace t3tune
