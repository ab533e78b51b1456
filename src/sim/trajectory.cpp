#include "t3tune/sim/trajectory.hpp"

#include <cmath>

#include "t3tune/core/csv_row.hpp"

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

namespace {

constexpr double kRho = 1.0, kExponent = 3.0 / 5.0;  // diagnostic surfaces of paper (40)

double Sigma2(const TrajectoryRow& r) { return r.out.sigma1_dot + kRho * SigReg(r.out.sigma1, kExponent); }

// The columns of trajectory.csv in order; sigma2 and sigma3 come from the sigma1 series (Row's arguments).
const std::vector<std::string>& ColumnNames() {
  static const std::vector<std::string> names = {
      "t",      "z1",     "z2",    "z3",    "zd1",  "zd2",  "zd3",        "e1",    "e2",     "e3",
      "u1",     "u2",     "u1_ff", "u2_ff", "u1_op", "u2_op", "u1_c",     "u2_c",  "sigma1", "sigma1_dot",
      "kappa",  "sigma2", "sigma3", "Fhat", "F_true", "saturated", "x",    "y",     "theta",  "v",
      "omega",  "xd",     "yd",    "thetad"};
  return names;
}

// One row's values, given sigma2 at the row and the derivative of the sigma2 series there.
std::vector<double> RowValues(const TrajectoryRow& r, double sigma2, double sigma2_dot) {
  return {r.t,        r.z[0],          r.z[1],          r.z[2],
          r.zd[0],    r.zd[1],         r.zd[2],         r.e[0],
          r.e[1],     r.e[2],          r.out.u[0],      r.out.u[1],
          r.out.u_ff[0], r.out.u_ff[1], r.out.u_op[0],  r.out.u_op[1],
          r.out.u_c[0], r.out.u_c[1],  r.out.sigma1,    r.out.sigma1_dot,
          r.out.kappa, sigma2,         sigma2_dot + kRho * SigReg(sigma2, kExponent),
          r.out.fhat, r.f_true,        r.out.saturated ? 1.0 : 0.0,
          r.pose.x,   r.pose.y,        r.pose.theta,    r.v,
          r.omega,    r.pose_d.x,      r.pose_d.y,      r.pose_d.theta};
}

}  // namespace

CsvTable TrajectoryToCsv(const Trajectory& trajectory) {
  const size_t n = trajectory.rows.size();
  std::vector<double> t(n), sigma2(n);
  for (size_t k = 0; k < n; ++k) {
    t[k] = trajectory.rows[k].t;
    sigma2[k] = Sigma2(trajectory.rows[k]);
  }
  const std::vector<double> sigma2_dot = Derivative(t, sigma2);
  const std::vector<std::string>& names = ColumnNames();
  std::vector<std::vector<double>> columns(names.size(), std::vector<double>(n));
  for (size_t k = 0; k < n; ++k) {
    const std::vector<double> v = RowValues(trajectory.rows[k], sigma2[k], sigma2_dot[k]);
    for (size_t c = 0; c < v.size(); ++c) columns[c][k] = v[c];
  }
  CsvTable table;
  for (size_t c = 0; c < names.size(); ++c) table.AddColumn(names[c], std::move(columns[c]));
  return table;
}

TrajectoryCsvWriter::TrajectoryCsvWriter(std::function<void(const std::string&)> write) : write_(std::move(write)) {
  write_(FormatCsvRow(ColumnNames()));
}

void TrajectoryCsvWriter::Add(const TrajectoryRow& row) {
  // Row k is written when row k + 1 arrives: its sigma2 derivative is the central difference over k - 1, k + 1
  // (one-sided at the first row), as Derivative computes it for the whole series.
  if (count_ > 0) Emit(count_ > 1 ? prev_ : cur_, cur_, row);
  prev_ = cur_;
  cur_ = row;
  ++count_;
}

void TrajectoryCsvWriter::Finish() {
  if (count_ == 1) write_(FormatCsvRow(RowValues(cur_, Sigma2(cur_), 0.0)));  // one row: derivative 0
  if (count_ > 1) Emit(prev_, cur_, cur_);
  count_ = 0;
}

void TrajectoryCsvWriter::Emit(const TrajectoryRow& a, const TrajectoryRow& row, const TrajectoryRow& b) {
  const double dot = (Sigma2(b) - Sigma2(a)) / (b.t - a.t);
  write_(FormatCsvRow(RowValues(row, Sigma2(row), dot)));
}

}  // namespace t3tune
