# expect: monte_carlo.perturbations.u0_mps
monte_carlo:
  perturbations:
    u0_mps: !Uniform {min: 0.3, max: -0.3}
