#include "t3tune/sim/trajectory.hpp"

#include <cmath>

namespace t3tune {
namespace {

// sig(x)^p regularised near 0 so that its numerical derivative stays bounded: x (x^2 + r^2)^((p - 1) / 2).
double SigReg(double x, double p) {
  constexpr double kR = 1e-6;
  return x * std::pow(x * x + kR * kR, 0.5 * (p - 1.0));
}

// Central differences inside, one-sided at the ends.
std::vector<double> Derivative(const std::vector<double>& t, const std::vector<double>& y) {
  const size_t n = y.size();
  std::vector<double> d(n, 0.0);
  if (n < 2) return d;
  for (size_t k = 0; k < n; ++k) {
    const size_t a = k == 0 ? 0 : k - 1, b = k + 1 == n ? n - 1 : k + 1;
    d[k] = (y[b] - y[a]) / (t[b] - t[a]);
  }
  return d;
}

}  // namespace

CsvTable TrajectoryToCsv(const Trajectory& trajectory) {
  constexpr double kRho = 1.0, kExponent = 3.0 / 5.0;  // diagnostic surfaces of paper (40)
  const size_t n = trajectory.rows.size();
  std::vector<double> t(n), sigma2(n);
  for (size_t k = 0; k < n; ++k) {
    const TrajectoryRow& r = trajectory.rows[k];
    t[k] = r.t;
    sigma2[k] = r.out.sigma1_dot + kRho * SigReg(r.out.sigma1, kExponent);
  }
  const std::vector<double> sigma2_dot = Derivative(t, sigma2);
  CsvTable table;
  auto column = [&](const char* name, auto get) {
    std::vector<double> v(n);
    for (size_t k = 0; k < n; ++k) v[k] = get(k, trajectory.rows[k]);
    table.AddColumn(name, std::move(v));
  };
  column("t", [](size_t, const TrajectoryRow& r) { return r.t; });
  const char* z_names[3] = {"z1", "z2", "z3"};
  const char* zd_names[3] = {"zd1", "zd2", "zd3"};
  const char* e_names[3] = {"e1", "e2", "e3"};
  for (int i = 0; i < 3; ++i) column(z_names[i], [i](size_t, const TrajectoryRow& r) { return r.z[i]; });
  for (int i = 0; i < 3; ++i) column(zd_names[i], [i](size_t, const TrajectoryRow& r) { return r.zd[i]; });
  for (int i = 0; i < 3; ++i) column(e_names[i], [i](size_t, const TrajectoryRow& r) { return r.e[i]; });
  column("u1", [](size_t, const TrajectoryRow& r) { return r.out.u[0]; });
  column("u2", [](size_t, const TrajectoryRow& r) { return r.out.u[1]; });
  column("u1_ff", [](size_t, const TrajectoryRow& r) { return r.out.u_ff[0]; });
  column("u2_ff", [](size_t, const TrajectoryRow& r) { return r.out.u_ff[1]; });
  column("u1_op", [](size_t, const TrajectoryRow& r) { return r.out.u_op[0]; });
  column("u2_op", [](size_t, const TrajectoryRow& r) { return r.out.u_op[1]; });
  column("u1_c", [](size_t, const TrajectoryRow& r) { return r.out.u_c[0]; });
  column("u2_c", [](size_t, const TrajectoryRow& r) { return r.out.u_c[1]; });
  column("sigma1", [](size_t, const TrajectoryRow& r) { return r.out.sigma1; });
  column("sigma1_dot", [](size_t, const TrajectoryRow& r) { return r.out.sigma1_dot; });
  column("kappa", [](size_t, const TrajectoryRow& r) { return r.out.kappa; });
  column("sigma2", [&](size_t k, const TrajectoryRow&) { return sigma2[k]; });
  column("sigma3", [&](size_t k, const TrajectoryRow&) { return sigma2_dot[k] + kRho * SigReg(sigma2[k], kExponent); });
  column("Fhat", [](size_t, const TrajectoryRow& r) { return r.out.fhat; });
  column("F_true", [](size_t, const TrajectoryRow& r) { return r.f_true; });
  column("saturated", [](size_t, const TrajectoryRow& r) { return r.out.saturated ? 1.0 : 0.0; });
  column("x", [](size_t, const TrajectoryRow& r) { return r.pose.x; });
  column("y", [](size_t, const TrajectoryRow& r) { return r.pose.y; });
  column("theta", [](size_t, const TrajectoryRow& r) { return r.pose.theta; });
  column("v", [](size_t, const TrajectoryRow& r) { return r.v; });
  column("omega", [](size_t, const TrajectoryRow& r) { return r.omega; });
  column("xd", [](size_t, const TrajectoryRow& r) { return r.pose_d.x; });
  column("yd", [](size_t, const TrajectoryRow& r) { return r.pose_d.y; });
  column("thetad", [](size_t, const TrajectoryRow& r) { return r.pose_d.theta; });
  return table;
}

}  // namespace t3tune
