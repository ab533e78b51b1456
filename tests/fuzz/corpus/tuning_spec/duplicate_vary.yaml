variables: [q0]
scenarios:
  vary:
    initial_error: [[1, 0, 1], [0, 0, 1]]
    initial_error: [[1, 0, 1], [0, 0, 1]]
