# expect: monte_carlo.perturbations.z0_m
monte_carlo:
  perturbations:
    z0_m: !TruncatedGaussian {mean: 0, stddev: 0.01, min: 10, max: 11}
