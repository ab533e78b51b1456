#include "t3tune/io/unicycle_log.hpp"

#include "t3tune/core/input_error.hpp"

namespace t3tune {

CsvTable UnicycleLogToChained(const CsvTable& log, const std::string& source, const UnicycleLogOptions& o) {
  if (o.wheel_speeds && !(o.wheel_radius > 0.0 && o.track_width > 0.0)) {
    throw InputError(source + ": wheel speeds need a wheel radius and a track width > 0");
  }
  const std::vector<double>& t = log.Column("t", source);
  const std::vector<double>& x = log.Column("x", source);
  const std::vector<double>& y = log.Column("y", source);
  const std::vector<double>& theta = log.Column("theta", source);
  const std::vector<double>& a = log.Column(o.wheel_speeds ? "wl" : "v", source);
  const std::vector<double>& b = log.Column(o.wheel_speeds ? "wr" : "omega", source);
  const size_t n = t.size();
  std::vector<double> z1(n), z2(n), z3(n), u1(n), u2(n);
  for (size_t k = 0; k < n; ++k) {
    const Pose p{x[k], y[k], theta[k]};
    double z[3], u[2];
    std::string why;
    if (!o.chart->PoseToChained(p, z, &why)) {
      // a table made in memory has no line numbers: header on line 1, row k on line k + 2
      throw InputError::AtLine(source, k < log.line_of_row.size() ? log.line_of_row[k] : static_cast<long>(k) + 2, why);
    }
    const double v = o.wheel_speeds ? o.wheel_radius * (b[k] + a[k]) / 2.0 : a[k];
    const double omega = o.wheel_speeds ? o.wheel_radius * (b[k] - a[k]) / o.track_width : b[k];
    o.chart->UnicycleToChained(p, v, omega, u);
    z1[k] = z[0];
    z2[k] = z[1];
    z3[k] = z[2];
    u1[k] = u[0];
    u2[k] = u[1];
  }
  CsvTable out;
  out.line_of_row = log.line_of_row;
  out.AddColumn("t", t);
  out.AddColumn("z1", std::move(z1));
  out.AddColumn("z2", std::move(z2));
  out.AddColumn("z3", std::move(z3));
  out.AddColumn("u1", std::move(u1));
  out.AddColumn("u2", std::move(u2));
  static const char* kConsumed[] = {"t", "x", "y", "theta", "v", "omega", "wl", "wr"};
  for (size_t c = 0; c < log.names.size(); ++c) {
    bool consumed = false;
    for (const char* name : kConsumed) consumed = consumed || log.names[c] == name;
    if (!consumed) out.AddColumn(log.names[c], log.columns[c]);
  }
  return out;
}

}  // namespace t3tune
