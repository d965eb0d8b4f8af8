# expect: monte_carlo.perturbations.mass_kg (scale: relative, times the nominal 0.235) = Uniform{min: -0.47, max: -0.2
# A relative dispersion is refused as the additive one it resolves to: -200 % ... -110 % of the mass.
monte_carlo:
  perturbations:
    mass_kg: !Uniform {min: -2, max: -1.1, scale: relative}
