# A generated validation ensemble for the MPI layout tests: 48 members of 1 s; the divergence bound |e| <= 2.5
# is close to the largest initial errors, so some members diverge and the layouts must agree on which.
description: "test: generated validation ensemble, 48 members"
objective: {w_rmse: 1.0, w_energy: 0.03, penalties: {diverged: 1000.0}}
scenarios:
  base: {t_final: 1.0, divergence_bound: 2.5}
  generate:
    count: 48
    seed: 11
    initial_error: {uniform: [[-2, 2], [-1, 1], [-2, 2]]}
    measurement_noise.variance: {uniform: [0, 0.05]}
    measurement_noise.seed: {integer: [1, 1000000]}
