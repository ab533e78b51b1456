# Monte-Carlo validation of tuned gains (t3tune validate --params runs/tune/tuned.json --spec tuning/validate.yaml):
# 4 096 generated scenarios of the case study: initial errors, measurement and process noise intensities and
# their seeds, and the disturbance switched off in about half of them.
description: "validation: 4096 generated scenarios of the case study"
objective: {w_rmse: 1.0, w_energy: 0.05, penalties: {total_variation: 0.002}}
scenarios:
  base: {t_final: 10.0}
  generate:
    count: 4096
    seed: 7
    initial_error: {uniform: [[-1.5, 1.5], [-0.5, 0.5], [-1.5, 1.5]]}
    measurement_noise.variance: {uniform: [0, 0.01]}
    measurement_noise.seed: {integer: [1, 1000000000]}
    process_noise.variance: {uniform: [0, 0.05]}
    process_noise.seed: {integer: [1, 1000000000]}
    disturbance: {choice: [case_study, zero]}
