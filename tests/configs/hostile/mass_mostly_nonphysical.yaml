# expect: monte_carlo.perturbations.mass_kg = Normal{mean: -1, stddev: 1e-09}: P(an invalid plant) = 1.0000
monte_carlo:
  perturbations:
    mass_kg: !Normal {mean: -1, stddev: 1.0e-9}
