# Every key of the simulation config (docs/simulator.md).
scenario:
  initial_error: [0.5, -0.25, 1.0]
  plant: mild
  disturbance: zero
  process_noise: {variance: 0.05, seed: 3}
  measurement_noise: {variance: 0.0, seed: 4}
  t_final: 2.0
  ts: 0.002
  dt: 0.001
  integrator: cvode
  cvode: {rtol: 1.0e-9, atol: 1.0e-11}
  divergence_bound: 500.0
controller:
  preset: paper
  parts: {feedforward: true, optimal: true, compensator: false, estimator: true, adaptation: false, saturation: true}
  optimal_inputs: both
  compensator_channel: u1
  couple_u1: false
  compensator_zeta: false
  anti_windup: true
  sigma_dot_source: filtered
  adaptation_signal: tracking_error
  estimator_target: error_dynamics
  estimator_type: t2
  u_max: 20.0
  gains: {eta: 0.5, l33: 2.0}
