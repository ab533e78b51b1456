#include "t3tune/dynamics/path_reference.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace t3tune {

double PathReference::Heading(double, const PathPoint& p) const { return std::atan2(p.y[1], p.x[1]); }

ReferenceSample PathReference::SampleAt(double t) const {
  const PathPoint p = Path(t);
  const double x1 = p.x[1], x2 = p.x[2], x3 = p.x[3];
  const double y1 = p.y[1], y2 = p.y[2], y3 = p.y[3];
  ReferenceSample r;
  if (chart_ == &XChart()) {
    const double turn = y2 * x1 - y1 * x2;  // x'^2 d(y'/x')/dt
    r.zd[0] = p.x[0];
    r.zd[1] = y1 / x1;
    r.zd[2] = p.y[0];
    r.ud[0] = x1;
    r.ud[1] = turn / (x1 * x1);
    r.ud_dot[0] = x2;
    r.ud_dot[1] = (y3 * x1 - y1 * x3) / (x1 * x1) - 2.0 * x2 * turn / (x1 * x1 * x1);
  } else {
    const double theta = Heading(t, p);
    const double v2 = x1 * x1 + y1 * y1, v = std::sqrt(v2);
    const double cross = x1 * y2 - y1 * x2, dot = x1 * x2 + y1 * y2;
    const double omega = cross / v2;
    const double theta_dd = ((x1 * y3 - y1 * x3) * v2 - 2.0 * cross * dot) / (v2 * v2);
    const double c = std::cos(theta), s = std::sin(theta);
    r.zd[0] = theta;
    r.zd[1] = p.x[0] * c + p.y[0] * s;
    r.zd[2] = p.x[0] * s - p.y[0] * c;
    r.ud[0] = omega;
    r.ud[1] = v - r.zd[2] * omega;
    r.ud_dot[0] = theta_dd;
    r.ud_dot[1] = dot / v - r.zd[1] * omega * omega - r.zd[2] * theta_dd;
  }
  r.zd_dot[0] = r.ud[0];
  r.zd_dot[1] = r.ud[1];
  r.zd_dot[2] = r.zd[1] * r.ud[0];
  return r;
}

void PathReference::Kinematics(double t, const double*, double* zd, double* ud) const {
  const ReferenceSample r = SampleAt(t);
  for (int i = 0; i < 3; ++i) zd[i] = r.zd[i];
  ud[0] = r.ud[0];
  ud[1] = r.ud[1];
}

double PathReference::FindSingularity(double t_final, double step) const {
  // A constant ud1 is checked at 0; finiteness at kConstantKindSamples + 1 points spread over the horizon
  // (or every step when that is fewer).
  constexpr long kConstantKindSamples = 1024;
  long n = static_cast<long>(std::ceil(t_final / step));
  if (ForwardInputIsConstant() && n > kConstantKindSamples) {
    n = kConstantKindSamples;
    step = t_final / static_cast<double>(n);
  }
  for (long k = 0; k <= n; ++k) {
    const double t = std::min(t_final, k * step);
    const ReferenceSample r = SampleAt(t);
    bool finite = true;
    for (double v : {r.zd[0], r.zd[1], r.zd[2], r.ud[0], r.ud[1], r.ud_dot[0], r.ud_dot[1]}) {
      finite = finite && std::isfinite(v);
    }
    if (!finite || std::fabs(r.ud[0]) < kMinForwardInput) return t;
  }
  return -1.0;
}

LinePath::LinePath(double speed, double angle, double x0, double y0)
    : PathReference(XChart()), speed_(speed), angle_(angle), x0_(x0), y0_(y0) {}

PathPoint LinePath::Path(double t) const {
  PathPoint p;
  p.x[1] = speed_ * std::cos(angle_);
  p.y[1] = speed_ * std::sin(angle_);
  p.x[0] = x0_ + p.x[1] * t;
  p.y[0] = y0_ + p.y[1] * t;
  return p;
}

nlohmann::json LinePath::Describe() const {
  return {{"kind", "line"}, {"speed", speed_}, {"angle", angle_}, {"start", {x0_, y0_}}};
}

PathPoint GraphPath::Path(double t) const {
  PathPoint p;
  p.x[0] = x0_ + speed_ * t;
  p.x[1] = speed_;
  double g[4];
  Graph(p.x[0], g);
  p.y[0] = y0_ + g[0];
  p.y[1] = g[1] * speed_;
  p.y[2] = g[2] * speed_ * speed_;
  p.y[3] = g[3] * speed_ * speed_ * speed_;
  return p;
}

LaneChangePath::LaneChangePath(double speed, double width, double length, double x_change, double x0, double y0)
    : GraphPath(speed, x0, y0), width_(width), length_(length), x_change_(x_change) {}

void LaneChangePath::Graph(double x, double* g) const {
  const double th = std::tanh((x - x_change_) / length_), sech2 = 1.0 - th * th, a = 0.5 * width_;
  g[0] = a * (1.0 + th);
  g[1] = a * sech2 / length_;
  g[2] = a * (-2.0 * th * sech2) / (length_ * length_);
  g[3] = a * sech2 * (6.0 * th * th - 2.0) / (length_ * length_ * length_);
}

nlohmann::json LaneChangePath::Describe() const {
  return {{"kind", "lane_change"}, {"speed", speed_},       {"width", width_},
          {"length", length_},     {"x_change", x_change_}, {"start", {x0_, y0_}}};
}

SinusoidPath::SinusoidPath(double speed, double amplitude, double wavelength, double x0, double y0)
    : GraphPath(speed, x0, y0), amplitude_(amplitude), wavelength_(wavelength) {}

void SinusoidPath::Graph(double x, double* g) const {
  const double k = 2.0 * M_PI / wavelength_, s = std::sin(k * (x - x0_)), c = std::cos(k * (x - x0_));
  g[0] = amplitude_ * s;
  g[1] = amplitude_ * k * c;
  g[2] = -amplitude_ * k * k * s;
  g[3] = -amplitude_ * k * k * k * c;
}

nlohmann::json SinusoidPath::Describe() const {
  return {{"kind", "sinusoid"}, {"speed", speed_}, {"amplitude", amplitude_}, {"wavelength", wavelength_},
          {"start", {x0_, y0_}}};
}

CirclePath::CirclePath(double speed, double radius, double cx, double cy, double start_angle, bool clockwise)
    : PathReference(HeadingChart()),
      speed_(speed),
      radius_(radius),
      cx_(cx),
      cy_(cy),
      phi0_(start_angle),
      sign_(clockwise ? -1.0 : 1.0) {}

PathPoint CirclePath::Path(double t) const {
  const double omega = sign_ * speed_ / radius_, phi = phi0_ + omega * t;
  const double c = std::cos(phi), s = std::sin(phi);
  PathPoint p;
  p.x[0] = cx_ + sign_ * radius_ * s;
  p.y[0] = cy_ - sign_ * radius_ * c;
  p.x[1] = speed_ * c;
  p.y[1] = speed_ * s;
  p.x[2] = -speed_ * omega * s;
  p.y[2] = speed_ * omega * c;
  p.x[3] = -speed_ * omega * omega * c;
  p.y[3] = -speed_ * omega * omega * s;
  return p;
}

nlohmann::json CirclePath::Describe() const {
  return {{"kind", "circle"},         {"speed", speed_},
          {"radius", radius_},        {"centre", {cx_, cy_}},
          {"start_angle", phi0_},     {"direction", sign_ > 0 ? "ccw" : "cw"}};
}

namespace {

// Second derivatives of the natural cubic spline through (t_i, v_i): the tridiagonal system of the knots'
// continuity conditions, solved by elimination (it is diagonally dominant, no pivoting needed).
std::vector<double> NaturalSplineMoments(const std::vector<double>& t, const std::vector<double>& v) {
  const size_t n = t.size();
  std::vector<double> m(n, 0.0), diag(n, 1.0), upper(n, 0.0), rhs(n, 0.0);
  for (size_t i = 1; i + 1 < n; ++i) {
    const double h0 = t[i] - t[i - 1], h1 = t[i + 1] - t[i];
    const double lower = h0;
    diag[i] = 2.0 * (h0 + h1);
    upper[i] = h1;
    rhs[i] = 6.0 * ((v[i + 1] - v[i]) / h1 - (v[i] - v[i - 1]) / h0);
    if (i > 1) {  // eliminate the sub-diagonal against row i - 1
      const double f = lower / diag[i - 1];
      diag[i] -= f * upper[i - 1];
      rhs[i] -= f * rhs[i - 1];
    }
  }
  for (size_t i = n - 2; i >= 1; --i) {
    m[i] = (rhs[i] - (i + 2 < n ? upper[i] * m[i + 1] : 0.0)) / diag[i];
    if (i == 1) break;
  }
  return m;
}

}  // namespace

TablePath::TablePath(std::vector<double> t, std::vector<double> x, std::vector<double> y, std::string source,
                     const std::string& chart)
    : PathReference(XChart()), t_(std::move(t)), x_(std::move(x)), y_(std::move(y)), source_(std::move(source)) {
  if (t_.size() < 4 || x_.size() != t_.size() || y_.size() != t_.size()) {
    throw std::invalid_argument("a table reference needs at least 4 rows of t, x, y");
  }
  for (size_t i = 1; i < t_.size(); ++i) {
    if (!(t_[i] > t_[i - 1])) throw std::invalid_argument("t must increase strictly");
  }
  sx_.m = NaturalSplineMoments(t_, x_);
  sy_.m = NaturalSplineMoments(t_, y_);
  heading_.resize(t_.size());
  bool advances_in_x = true;
  for (size_t i = 0; i < t_.size(); ++i) {
    double dx[4], dy[4];
    Eval(x_, sx_, t_[i], dx);
    Eval(y_, sy_, t_[i], dy);
    advances_in_x = advances_in_x && dx[1] > kMinForwardInput;
    const double raw = std::atan2(dy[1], dx[1]);
    heading_[i] = i == 0 ? raw : raw + 2.0 * M_PI * std::round((heading_[i - 1] - raw) / (2.0 * M_PI));
  }
  const RobotChart* c = chart.empty() ? (advances_in_x ? &XChart() : &HeadingChart()) : ChartByName(chart);
  if (c == nullptr) throw std::invalid_argument("unknown chart '" + chart + "' (x, heading)");
  SetChart(*c);
}

size_t TablePath::Interval(double t) const {
  const auto it = std::upper_bound(t_.begin(), t_.end(), t);
  const size_t i = it == t_.begin() ? 0 : static_cast<size_t>(it - t_.begin()) - 1;
  return std::min(i, t_.size() - 2);
}

void TablePath::Eval(const std::vector<double>& v, const Spline& s, double t, double* out) const {
  const size_t i = Interval(t);
  const double h = t_[i + 1] - t_[i], a = t_[i + 1] - t, b = t - t_[i];
  const double m0 = s.m[i], m1 = s.m[i + 1];
  const double c0 = v[i] / h - m0 * h / 6.0, c1 = v[i + 1] / h - m1 * h / 6.0;
  out[0] = m0 * a * a * a / (6.0 * h) + m1 * b * b * b / (6.0 * h) + c0 * a + c1 * b;
  out[1] = -m0 * a * a / (2.0 * h) + m1 * b * b / (2.0 * h) - c0 + c1;
  out[2] = (m0 * a + m1 * b) / h;
  out[3] = (m1 - m0) / h;
}

PathPoint TablePath::Path(double t) const {
  PathPoint p;
  Eval(x_, sx_, t, p.x);
  Eval(y_, sy_, t, p.y);
  return p;
}

double TablePath::Heading(double t, const PathPoint& p) const {
  const size_t i = Interval(t);
  const double w = std::clamp((t - t_[i]) / (t_[i + 1] - t_[i]), 0.0, 1.0);
  const double guess = (1.0 - w) * heading_[i] + w * heading_[i + 1];
  const double raw = std::atan2(p.y[1], p.x[1]);
  return raw + 2.0 * M_PI * std::round((guess - raw) / (2.0 * M_PI));
}

nlohmann::json TablePath::Describe() const { return {{"kind", "table"}, {"file", source_}, {"chart", Chart().Name()}}; }

}  // namespace t3tune
