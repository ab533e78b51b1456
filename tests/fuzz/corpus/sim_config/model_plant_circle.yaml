scenario:
  plant: {kind: model, file: ../models/valid_t3.json}
  reference: {kind: circle, speed: 1, radius: 2, centre: [0, 0], start_angle: 0, direction: cw, chart: heading}
controller:
  estimator_model: ../models/valid_t1.json
