# expect: reaches [-2.25, 2.25] rad. Violated constraint: |pitch0_rad| < pi/2
# A normal's reach is its mean +- 3 stddev: stddev 0.75 rad reaches 2.25 rad, beyond pi/2.
monte_carlo:
  samples: 10
  perturbations:
    pitch0_rad: !Gaussian {mean: 0, stddev: 0.75}
