controller:
  gains: {eta: -2}
