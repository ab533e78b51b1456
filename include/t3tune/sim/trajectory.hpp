// A recorded closed-loop run on the output grid, and its CSV form (SPEC section 9 columns):
//   t, z1..z3, zd1..zd3, e1..e3, u1, u2, u1_ff, u2_ff, u1_op, u2_op, u1_c, u2_c,
//   sigma1, sigma1_dot, kappa, sigma2, sigma3, Fhat, F_true, saturated,
//   x, y, theta, v, omega, xd, yd, thetad        (the pose [m, m, rad] and unicycle inputs [m/s, rad/s] in the
//                                                 reference's chart, robot_chart.hpp)
// z is the true state (zd + e); Fhat is the controller's estimate of Delta = F(z) - F(zd) + d and F_true is
// that Delta (SPEC section 1). u at t_k is the input held over [t_k, t_{k+1}); in the last row (t = T) it is
// the controller output at T, never applied. sigma2, sigma3 are the diagnostic surfaces of paper (40),
// computed afterwards from the sigma1 series (rho1 = rho2 = 1, q/p = 3/5, sig(x)^p regularised near 0), for
// plots only.
#pragma once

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
  void Clear() { rows.clear(); }
};

CsvTable TrajectoryToCsv(const Trajectory& trajectory);

}  // namespace t3tune
