scenario:
  t_final: ten
