// References from paths of a wheeled robot in the plane, (x(t), y(t)) [m], followed forward (v > 0). The
// chained-form reference follows by flatness in the path's chart (robot_chart.hpp), with derivatives exact for
// the parametric kinds and from a cubic spline through the samples for a table:
//   x-chart:  zd = (x, y'/x', y), ud1 = x', ud2 = (y'' x' - y' x'') / x'^2
//   heading:  theta = atan2(y', x') (continuous), v = |p'|, omega = (x' y'' - y' x'') / v^2,
//             zd = (theta, x cos + y sin, x sin - y cos), ud1 = omega, ud2 = v - zd3 omega
// and ud' from the third derivatives. zd3' = zd2 ud1 holds exactly (the kinematic chained form).
//
// Kinds (each with its parameters; times in s, lengths in m, angles in rad, speeds in m/s):
//   LinePath        x = x0 + v t cos(a), y = y0 + v t sin(a)                                    (x-chart)
//   LaneChangePath  x = x0 + v t, y = y0 + (width / 2) (1 + tanh((x - x_change) / length))     (x-chart)
//   SinusoidPath    x = x0 + v t, y = y0 + amplitude sin(2 pi (x - x0) / wavelength)           (x-chart)
//   CirclePath      centre c, radius R, p = c + s R (sin phi, -cos phi), phi = phi0 + s v t / R,
//                   s = +1 counter-clockwise, -1 clockwise; heading = phi                      (heading chart)
//   TablePath       samples t, x, y (a CSV), natural cubic spline through each coordinate       (x-chart if x'
//                   stays > 0, else heading)
// A path singular in its chart (|ud1| below kMinForwardInput somewhere on the horizon) is refused by
// FindSingularity with the time at which it happens.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "t3tune/dynamics/reference.hpp"

namespace t3tune {

// Position and its first three time derivatives: x[k] = d^k x / dt^k.
struct PathPoint {
  double x[4] = {0, 0, 0, 0};
  double y[4] = {0, 0, 0, 0};
};

constexpr double kMinForwardInput = 1e-3;  // |ud1| below this is singular (the chained form needs ud1 != 0)

class PathReference : public ReferenceTrajectory {
 public:
  explicit PathReference(const RobotChart& chart) : chart_(&chart) {}
  virtual PathPoint Path(double t) const = 0;
  // The heading at t, continuous in t (the default is atan2(y', x'), continuous while x' > 0).
  virtual double Heading(double t, const PathPoint& p) const;

  void Kinematics(double t, const double* s, double* zd, double* ud) const override;
  ReferenceSample SampleGiven(double t, const double*, double) const override { return SampleAt(t); }
  const RobotChart& Chart() const override { return *chart_; }
  void SetChart(const RobotChart& chart) { chart_ = &chart; }

  // The first time in [0, t_final] where |ud1| < kMinForwardInput or the sample is not finite; a negative
  // value when there is none. Scanned every `step` s, except for a kind whose ud1 does not depend on t: there
  // a bounded number of samples decides (its entries are constants times bounded functions of t, so one that
  // overflows shows wherever that function is not 0), and the cost does not grow with t_final.
  double FindSingularity(double t_final, double step) const;
  // True when ud1 is the same at every t in the current chart (a line; a graph y = g(x) at constant speed in
  // the x-chart; a circle in the heading chart).
  virtual bool ForwardInputIsConstant() const { return false; }

 private:
  ReferenceSample SampleAt(double t) const;
  const RobotChart* chart_;
};

class LinePath final : public PathReference {
 public:
  LinePath(double speed, double angle, double x0, double y0);
  PathPoint Path(double t) const override;
  bool ForwardInputIsConstant() const override { return true; }  // ud1 = x' = v cos(a), or theta' = 0
  nlohmann::json Describe() const override;

 private:
  double speed_, angle_, x0_, y0_;
};

// Paths y = g(x) with x = x0 + v t: lane change and sinusoid share the chain rule.
class GraphPath : public PathReference {
 public:
  GraphPath(double speed, double x0, double y0) : PathReference(XChart()), speed_(speed), x0_(x0), y0_(y0) {}
  PathPoint Path(double t) const override;
  // In the x-chart ud1 = x' = v.
  bool ForwardInputIsConstant() const override { return &Chart() == &XChart(); }

 protected:
  // g and its first three derivatives in x, at x (the offset y0 is added by Path).
  virtual void Graph(double x, double* g) const = 0;
  double speed_, x0_, y0_;
};

class LaneChangePath final : public GraphPath {
 public:
  LaneChangePath(double speed, double width, double length, double x_change, double x0, double y0);
  nlohmann::json Describe() const override;

 private:
  void Graph(double x, double* g) const override;
  double width_, length_, x_change_;
};

class SinusoidPath final : public GraphPath {
 public:
  SinusoidPath(double speed, double amplitude, double wavelength, double x0, double y0);
  nlohmann::json Describe() const override;

 private:
  void Graph(double x, double* g) const override;
  double amplitude_, wavelength_;
};

class CirclePath final : public PathReference {
 public:
  CirclePath(double speed, double radius, double cx, double cy, double start_angle, bool clockwise);
  PathPoint Path(double t) const override;
  double Heading(double t, const PathPoint&) const override { return phi0_ + sign_ * speed_ / radius_ * t; }
  // In the heading chart ud1 = theta' = s v / R.
  bool ForwardInputIsConstant() const override { return &Chart() != &XChart(); }
  nlohmann::json Describe() const override;

 private:
  double speed_, radius_, cx_, cy_, phi0_, sign_;
};

class TablePath final : public PathReference {
 public:
  // Strictly increasing t, at least 4 samples (std::invalid_argument otherwise). `source` is kept for
  // Describe(). The chart: "x", "heading" or "" (x if x' > 0 at every sample, else heading).
  TablePath(std::vector<double> t, std::vector<double> x, std::vector<double> y, std::string source,
            const std::string& chart);
  PathPoint Path(double t) const override;
  double Heading(double t, const PathPoint& p) const override;
  double EndTime() const override { return t_.back(); }
  nlohmann::json Describe() const override;

 private:
  struct Spline {
    std::vector<double> m;  // second derivatives at the knots (natural: 0 at both ends)
  };
  size_t Interval(double t) const;
  void Eval(const std::vector<double>& v, const Spline& s, double t, double* out) const;
  std::vector<double> t_, x_, y_;
  Spline sx_, sy_;
  std::vector<double> heading_;  // unwrapped heading at the knots
  std::string source_;
};

}  // namespace t3tune
