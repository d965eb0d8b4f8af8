# expect: monte_carlo.samples = 9223372036854775807. Violated constraint
monte_carlo:
  samples: 9223372036854775807
