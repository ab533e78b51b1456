# The base simulation config of tuning/hold_manifold.yaml: the case study with the hold_manifold preset.
controller:
  preset: hold_manifold
