# expect: monte_carlo.seed = 18446744073709551616. Violated constraint: seed <= 2^64 - 1
monte_carlo:
  seed: 18446744073709551616
