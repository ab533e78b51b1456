# Your robot instead of the paper's: a differential-drive robot whose unknown dynamics are a formula, doing a
# 2 m lane change at 1 m/s (the x-chart: z1 = x, z2 = tan(theta), z3 = y). Three starts beside the path, with
# and without measurement noise. `t3tune tune --spec tuning/lane_change.yaml --out runs/lane` tunes the gains.
description: "lane change at 1 m/s, F = 0.8 sin(z1) + 0.3 z2^2 - 0.2 z3, d = 0.2 sin(0.5 t)"
variables:
  - {name: l11, lower: 0.01, upper: 100}
  - {name: l22, lower: 0.01, upper: 100}
  - {name: l33, lower: 0.01, upper: 100}
  - {name: q0, lower: 0.001, upper: 10000}
  - {name: eta, lower: 0.0001, upper: 10}
  - {name: mu, lower: 1, upper: 100000}
  - {name: c1, lower: -5, upper: 5}
  - {name: c2, lower: -5, upper: 5}
objective:
  w_rmse: 1.0
  w_energy: 0.01
  penalties: {total_variation: 0.002, diverged: 1.0e6}
scenarios:
  base:
    plant: {kind: expression, F: "0.8*sin(z1) + 0.3*z2^2 - 0.2*z3", d: "0.2*sin(0.5*t)"}
    reference: {kind: lane_change, speed: 1.0, width: 2.0, length: 1.5, x_change: 5.0}
    t_final: 10.0
  vary:
    initial_pose: [{x: -0.3, y: 0.4, theta: 0.2}, {x: 0.2, y: -0.5, theta: -0.3}, {x: 0.0, y: 0.8, theta: 0.0}]
    measurement_noise: [{variance: 0.0}, {variance: 1.0e-4, seed: 3}]
aggregate: mean
algorithm: BOBYQA
seed: 1
budget: {max_evaluations: 200, max_wall_seconds: 0}
initial_step: 0.2
checkpoint_interval_seconds: 10
