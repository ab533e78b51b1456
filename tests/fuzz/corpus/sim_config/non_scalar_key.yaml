scenario: {[1, 2]: 3}
