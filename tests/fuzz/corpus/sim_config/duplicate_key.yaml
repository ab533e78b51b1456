scenario:
  t_final: 0.2
  t_final: 0.3
