# The hold_manifold preset (docs/controller.md, "The hold-manifold law") tuned on the objective and the 8 scenarios
# of tuning/paper.yaml (4 initial errors x {no noise, process noise 0.05}): the optimal part's diagonal P, q0 and
# the target's gains. A reduced budget (60 evaluations, about 15 s on 2 cores); docs/results.md reports the
# result (`t3tune tune --spec tuning/hold_manifold.yaml --out runs/tune-hold --threads 2`).
description: "case study, hold_manifold preset, reduced budget"

config: hold_manifold_sim.yaml
variables:
  - {name: l11, lower: 0.01, upper: 100}
  - {name: l22, lower: 0.01, upper: 100}
  - {name: l33, lower: 0.01, upper: 100}
  - {name: q0, lower: 0.001, upper: 10000}
  - {name: hold_tau, lower: 0.001, upper: 5}
  - {name: hold_max, lower: 0.05, upper: 5}
  - {name: hold_j1, lower: -3, upper: 3}
  - {name: hold_j2, lower: -3, upper: 3}
  - {name: hold_j3, lower: -3, upper: 3}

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
budget: {max_evaluations: 60, max_wall_seconds: 0}
initial_step: 0.2
checkpoint_interval_seconds: 10
