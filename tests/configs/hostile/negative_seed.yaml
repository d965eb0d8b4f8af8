# expect: monte_carlo.seed
monte_carlo:
  seed: -4
