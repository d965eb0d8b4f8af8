# expect: monte_carlo.perturbations.mass_kg = Uniform{min: -0.5, max: -0.3}: every value leaves no physical plant (d <= -0.235 breaks mass_kg > 0)
monte_carlo:
  perturbations:
    mass_kg: !Uniform {min: -0.5, max: -0.3}
