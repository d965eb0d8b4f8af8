# expect: monte_carlo.perturbations.u0_mps
monte_carlo:
  perturbations:
    u0_mps: [1, 2, 3]
