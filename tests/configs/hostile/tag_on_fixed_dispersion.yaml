# expect: monte_carlo.perturbations.mass_kg = !Uniform 0.01: a YAML tag
monte_carlo:
  perturbations:
    mass_kg: !Uniform 0.01
