# expect: monte_carlo.perturbations.w0_mps
monte_carlo:
  perturbations:
    w0_mps: !Gaussian {mean: 0, stddev: 0}
