# expect: monte_carlo.samples
monte_carlo:
  samples: 0
