# Some candidates diverge (tests): a global search (CRS2) over wide gain ranges, with the divergence bound of
# every rollout lowered to |e| <= 3 (e(0) has |e| <= 1.5), so gain sets that let the error swing out are
# reported diverged, priced by the penalty, and must not stop the run or become the best.
variables:
  - {name: q0, lower: 0.001, upper: 1000.0}
  - {name: l11, lower: 0.01, upper: 100.0}
objective: {w_rmse: 1.0, w_energy: 0.03, penalties: {diverged: 1000.0}}
scenarios:
  base: {t_final: 3.0, divergence_bound: 3.0}
  vary:
    initial_error: [[1, 0, 1], [-1, 0.5, 0.5]]
algorithm: CRS2
seed: 2
budget: {max_evaluations: 60}
