# expect: sweep.axes[0] (mass_kg over [min, max]) = Uniform{min: 0.3, max: 0.5}: every value leaves no physical plant that can hover
monte_carlo:
  samples: 10
  perturbations:
    u0_mps: !Uniform {min: -0.1, max: 0.1}
sweep:
  axes:
    - {target: mass_kg, min: 0.3, max: 0.5, points: 9}
