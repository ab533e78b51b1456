base: &b {speed: 0.5}
scenario:
  reference: {kind: sinusoid, amplitude: 0.5, wavelength: 10, start: [0, 1]}
  initial_error: [0.1, 0.0, -0.1]
  integrator: rk4
controller: {preset: paper, gains: {eta: 0.5, eta: 0.6}}
