# expect: with sampler latin_hypercube would need 7.5 GiB for its permutations (1 random dimensions
monte_carlo:
  samples: 2000000000
  sampler: latin_hypercube
  perturbations:
    u0_mps: !Uniform {min: -0.1, max: 0.1}
