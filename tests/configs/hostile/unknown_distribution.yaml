# expect: monte_carlo.perturbations.u0_mps
monte_carlo:
  perturbations:
    u0_mps: !Weibull {shape: 2}
