# One second of the case study with both noise kinds: a quick closed-loop run for tests and examples.
scenario:
  t_final: 1.0
  process_noise: {variance: 0.01, seed: 11}
  measurement_noise: {variance: 0.001, seed: 12}
controller:
  preset: default
  gains: {mu: 500}
