scenario:
  plant: {kind: expression, F: "0.8*sin(z1) + 0.3*z2^2 - 0.2*z3", d: "0.2*sin(0.5*t)"}
  reference: {kind: lane_change, speed: 1.0, width: 2.0, length: 1.5, x_change: 5.0}
  t_final: 1.0
controller: {preset: default}
