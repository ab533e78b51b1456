# A base simulation config for the spec tests: its gains are the "default gains" of a spec that uses it,
# its scenario the start of every member.
scenario:
  t_final: 3.0
  measurement_noise: {variance: 0.01, seed: 5}
controller:
  gains: {eta: 0.2, q0: 4.0}
