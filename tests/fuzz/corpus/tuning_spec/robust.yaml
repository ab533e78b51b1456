# Robust tuning over the noise levels of the paper's Table 2: process noise of variance 0, 0.05 and 0.1 on z3'
# (two seeds for each non-zero level), from two initial errors. The objective of a candidate is the 0.9
# quantile of its 10 rollouts instead of the mean, so a gain set that is good on average but poor under one
# noise realisation loses. Variables and objective as in paper.yaml.
description: "robust: process noise variance 0 / 0.05 / 0.1, 2 seeds, 2 initial errors, 0.9 quantile"
variables:
  - {name: l11, lower: 0.01, upper: 100}
  - {name: l21, lower: -10, upper: 10}
  - {name: l22, lower: 0.01, upper: 100}
  - {name: l31, lower: -10, upper: 10}
  - {name: l32, lower: -10, upper: 10}
  - {name: l33, lower: 0.01, upper: 100}
  - {name: q0, lower: 0.001, upper: 10000}
  - {name: eta, lower: 0.0001, upper: 10}
  - {name: eps, lower: 0.0001, upper: 10}
  - {name: delta, lower: 0.001, upper: 10}
  - {name: mu, lower: 1, upper: 100000}
  - {name: observer_gain, lower: 1, upper: 1000}
  - {name: c1, lower: -5, upper: 5}
  - {name: c2, lower: -5, upper: 5}
objective:
  w_rmse: 1.0
  w_energy: 0.05
  penalties: {total_variation: 0.002, diverged: 1.0e6}
scenarios:
  vary:
    process_noise:
      - {variance: 0.0}
      - {variance: 0.05, seed: 21}
      - {variance: 0.05, seed: 22}
      - {variance: 0.1, seed: 23}
      - {variance: 0.1, seed: 24}
    initial_error: [[1, 0, 1], [-1, 0.5, 0.5]]
aggregate: quantile
quantile: 0.9
algorithm: BOBYQA
seed: 1
budget: {max_evaluations: 400}
initial_step: 0.2
