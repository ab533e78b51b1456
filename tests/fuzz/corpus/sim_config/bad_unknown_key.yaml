scenario:
  t_final: 1.0
  integrater: rk4
