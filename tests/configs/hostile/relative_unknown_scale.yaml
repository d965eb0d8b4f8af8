# expect: monte_carlo.perturbations.mass_kg.scale = percent. Violated constraint: one of additive, relative
monte_carlo:
  perturbations:
    mass_kg: !Normal {mean: 0, stddev: 0.05, scale: percent}
