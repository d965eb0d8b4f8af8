# expect: monte_carlo.samples
monte_carlo:
  samples: 4294967296
  sampler: latin_hypercube
  perturbations:
    u0_mps: !Uniform {min: -0.3, max: 0.3}
