# expect: monte_carlo.perturbations.u0_mps.max
monte_carlo:
  perturbations:
    u0_mps: !Uniform {min: -0.3}
