# expect: every value leaves no physical plant that can hover (d <= -1.8 breaks max_thrust_ratio > 0; -1.8 < d <= -0.8 breaks max_thrust_ratio > 1
monte_carlo:
  perturbations:
    max_thrust_ratio: !Uniform {min: -3, max: -1}
