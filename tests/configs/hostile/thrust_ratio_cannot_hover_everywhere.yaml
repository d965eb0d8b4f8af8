# expect: monte_carlo.perturbations.max_thrust_ratio = Fixed{value: -0.8}: every value leaves no physical plant that can hover
monte_carlo:
  perturbations:
    max_thrust_ratio: -0.8
