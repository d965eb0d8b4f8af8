# expect: monte_carlo.perturbations.u0_mps.scale = relative. Violated constraint: a plant parameter
# A relative dispersion of an initial-state error: u0_mps has no nominal value to be a fraction of.
monte_carlo:
  perturbations:
    u0_mps: !Uniform {min: -0.1, max: 0.1, scale: relative}
