# A short-horizon ensemble for the command-line tests: 4 members of 2 s, 3 gains, 2 starts.
description: "test: short horizon, 4 scenarios"
variables:
  - {name: l11, lower: 0.05, upper: 5.0}
  - {name: q0, lower: 0.1, upper: 1000.0}
  - {name: eta, lower: 0.001, upper: 1.0}
objective: {w_rmse: 1.0, w_energy: 0.03}
scenarios:
  base: {t_final: 2.0}
  vary:
    initial_error: [[1, 0, 1], [-1, 0.5, 0.5]]
    process_noise: [{variance: 0.0}, {variance: 0.05, seed: 4}]
algorithm: SBPLX
starts: 2
seed: 5
budget: {max_evaluations: 40}
