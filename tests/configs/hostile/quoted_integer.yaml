# expect: monte_carlo.samples = "100" (quoted, so text). Expected an integer: write it unquoted
monte_carlo:
  samples: "100"
