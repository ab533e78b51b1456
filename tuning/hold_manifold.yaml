# The hold_manifold preset (docs/controller.md, "The hold-manifold law") tuned for tracking under measurement
# noise: the case study (e(0) = [1, 0, 1]) without noise and with measurement noise of intensity 1e-6 and 1e-4
# unit^2 s (1e-4: the paper's largest "variance" 0.1 read per sample at Ts = 1 ms), several noise seeds each.
# The tuner starts from the gain table's values (the default preset's P and q0, the target's default gains), not
# from the preset's hand-chosen ones. The seeds here (1001..) are not among the seeds the result is evaluated on
# (2 + 7 k, workflows/noise_evaluation.hpp).
# `t3tune tune --spec tuning/hold_manifold.yaml --out runs/tune-hold --threads 2`; the tuned point evaluated over
# 20 seeds: `./build/bench/hold_manifold_bench spec=tuning/hold_manifold.yaml` (docs/controller.md).
description: "case study, hold_manifold preset, measurement noise 0 / 1e-6 / 1e-4"

config: hold_manifold_sim.yaml
variables:
  - {name: l11, lower: 0.01, upper: 100, initial: 0.5}
  - {name: l22, lower: 0.01, upper: 100, initial: 5}
  - {name: l33, lower: 0.01, upper: 100, initial: 3}
  - {name: q0, lower: 0.001, upper: 100, initial: 10}
  - {name: hold_tau, lower: 0.001, upper: 5, initial: 0.05}
  - {name: hold_max, lower: 0.05, upper: 5, initial: 1}
  - {name: hold_j1, lower: -3, upper: 3, initial: 1}
  - {name: hold_j2, lower: -3, upper: 3, initial: 1}
  - {name: hold_j3, lower: -3, upper: 3, initial: 1}

# Per rollout: the tracking RMSE alone (the goal is tracking). Total variation of u is not priced: under
# measurement noise it is the noise's (about 1e5 at 1e-4 for every controller, the oracle's too) and would
# swamp the RMSE at any weight that matters without noise; it is checked after tuning instead.
objective:
  w_rmse: 1.0
  w_energy: 0.0
  penalties: {diverged: 1.0e6}

scenarios:
  base: {initial_error: [1, 0, 1]}
  list:
    - {name: clean}
    - {name: r1e-6_a, measurement_noise: {intensity: 1.0e-6, seed: 1001}}
    - {name: r1e-6_b, measurement_noise: {intensity: 1.0e-6, seed: 1002}}
    - {name: r1e-4_a, measurement_noise: {intensity: 1.0e-4, seed: 1001}}
    - {name: r1e-4_b, measurement_noise: {intensity: 1.0e-4, seed: 1002}}
    - {name: r1e-4_c, measurement_noise: {intensity: 1.0e-4, seed: 1003}}

aggregate: mean
algorithm: BOBYQA
starts: 1
seed: 1
budget: {max_evaluations: 80, max_wall_seconds: 0}
initial_step: 0.2
checkpoint_interval_seconds: 10
