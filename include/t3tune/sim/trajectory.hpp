// A recorded closed-loop run on the output grid, and its CSV form (docs/formats.md, "Trajectory CSV"):
//   t, z1..z3, zd1..zd3, e1..e3, u1, u2, u1_ff, u2_ff, u1_op, u2_op, u1_c, u2_c,
//   sigma1, sigma1_dot, kappa, sigma2, sigma3, Fhat, F_true, saturated,
//   x, y, theta, v, omega, xd, yd, thetad        (the pose [m, m, rad] and unicycle inputs [m/s, rad/s] in the
//                                                 reference's chart, robot_chart.hpp)
// z is the true state (zd + e); Fhat is the controller's estimate of Delta = F(z) - F(zd) + d and F_true is
// that Delta (docs/definitions.md, "Plant and reference"). u at t_k is the input held over [t_k, t_{k+1}); in the last row (t = T) it is
// the controller output at T, never applied. sigma2, sigma3 are the diagnostic surfaces of paper (40),
// computed afterwards from the sigma1 series (rho1 = rho2 = 1, q/p = 3/5, sig(x)^p regularised near 0), for
// plots only.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "t3tune/control/controller.hpp"
#include "t3tune/core/csv_table.hpp"
#include "t3tune/dynamics/robot_chart.hpp"

namespace t3tune {

struct TrajectoryRow {
  double t = 0.0;
  double z[3] = {0, 0, 0}, zd[3] = {0, 0, 0}, e[3] = {0, 0, 0};
  ControllerOutput out;
  double f_true = 0.0;
  Pose pose, pose_d;            // the robot's and the reference's pose in the reference's chart
  double v = 0.0, omega = 0.0;  // u read as unicycle inputs [m/s, rad/s]
};

struct Trajectory {
  std::vector<TrajectoryRow> rows;
  // When set, the simulation hands each row to `sink` as it is computed and `rows` stays empty, so memory does
  // not grow with the horizon (simulate streams trajectory.csv this way).
  std::function<void(const TrajectoryRow&)> sink;
  void Clear() { rows.clear(); }
  void Add(const TrajectoryRow& row) {
    if (sink) {
      sink(row);
    } else {
      rows.push_back(row);
    }
  }
};

CsvTable TrajectoryToCsv(const Trajectory& trajectory);

// The same CSV text as FormatCsv(TrajectoryToCsv(...)), produced row by row: the header at construction, each
// row (one behind, for the sigma2 derivative) through `write`, the last at Finish(). Memory is constant.
class TrajectoryCsvWriter {
 public:
  explicit TrajectoryCsvWriter(std::function<void(const std::string&)> write);
  void Add(const TrajectoryRow& row);
  void Finish();

 private:
  void Emit(const TrajectoryRow& before, const TrajectoryRow& row, const TrajectoryRow& after);
  std::function<void(const std::string&)> write_;
  TrajectoryRow prev_, cur_;
  size_t count_ = 0;
};

}  // namespace t3tune
