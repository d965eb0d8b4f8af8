# expect: monte_carlo.samples
monte_carlo:
  samples: 2199023255553
