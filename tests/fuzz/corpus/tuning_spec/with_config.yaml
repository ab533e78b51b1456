# Uses base_config.yaml (relative to this file).
config: base_config.yaml
variables: [eta, {name: q0, lower: 1.0, upper: 100.0}]
scenarios:
  list:
    - {name: nominal}
    - {name: other_seed, measurement_noise: {seed: 9}}
