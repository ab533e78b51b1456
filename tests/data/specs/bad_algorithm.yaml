# Malformed on purpose (tests): the algorithm does not exist.
variables: [eta]
scenarios:
  list: [{name: nominal, t_final: 1.0}]
algorithm: LBFGS
