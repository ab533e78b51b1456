# The default tuning spec: the paper's case study (docs/definitions.md#plant-and-reference; F = z1 + z2^2 + z3, d = sin(0.1 pi t),
# T = 10 s, Ts = 1e-3 s) with the default controller preset, over 8 scenarios: four initial errors (Table 1's
# [1, 0, 1] first), each without and with process noise of variance 0.05 on z3' (the paper's "noise added to
# the dynamics"). `t3tune tune` uses it when no --spec is given. docs/tuning.md explains the choices.
description: "case study, default preset, 4 initial errors x {no noise, process noise 0.05}"

# The optimal law's P = L L^T (all six entries: the off-diagonal ones couple the error components), its state
# cost, the compensator and the estimator. Bounds are narrower than the gains' own ranges so that the
# normalised step of the optimiser means something; initial values are the preset's ("default gains").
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

# Per rollout: RMSE + 0.05 * energy + 0.002 * total variation (chattering). At the default gains on the case
# study the three terms are about 1.0, 1.6 and 0.05 (0.25 with noise): tracking first, with input effort and
# chattering priced in.
objective:
  w_rmse: 1.0
  w_energy: 0.05
  penalties: {total_variation: 0.002, diverged: 1.0e6}

scenarios:
  vary:
    initial_error: [[1, 0, 1], [-1, 0, -1], [0.5, 0.5, -0.5], [1.5, -0.5, 0.5]]
    process_noise: [{variance: 0.0}, {variance: 0.05, seed: 11}]

aggregate: mean
algorithm: BOBYQA
starts: 1
seed: 1
budget: {max_evaluations: 400, max_wall_seconds: 0}
initial_step: 0.2
checkpoint_interval_seconds: 10
