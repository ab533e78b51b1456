// A wheeled robot's log in its own coordinates, converted to the chained-form log that identification reads
// (`t3tune identify --frame unicycle`):
//   in:  t [s], x [m], y [m], theta [rad], and v [m/s], omega [rad/s]
//        (or, with wheels, the wheel speeds wl, wr [rad/s]: v = r (wr + wl) / 2, omega = r (wr - wl) / track)
//   out: t, z1, z2, z3, u1, u2 through the chart (dynamics/robot_chart.hpp); other columns (F_true) are kept.
// A pose outside the chart's domain is an InputError naming the file and line.
#pragma once

#include <string>

#include "t3tune/core/csv_table.hpp"
#include "t3tune/dynamics/robot_chart.hpp"

namespace t3tune {

struct UnicycleLogOptions {
  const RobotChart* chart = &XChart();
  bool wheel_speeds = false;  // columns wl, wr instead of v, omega
  double wheel_radius = 0.0;  // [m], > 0 with wheel_speeds
  double track_width = 0.0;   // [m], distance between the wheels, > 0 with wheel_speeds
};

CsvTable UnicycleLogToChained(const CsvTable& log, const std::string& source, const UnicycleLogOptions& options);

}  // namespace t3tune
