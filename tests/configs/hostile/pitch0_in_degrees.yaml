# expect: monte_carlo.perturbations.pitch0_rad = Uniform{min: -5, max: 5} reaches [-5, 5] rad. Violated constraint: |pitch0_rad| < pi/2
# Degrees typed as radians: an initial pitch error of +-5 rad starts the vehicle on its side or back (issue 26, item 5).
monte_carlo:
  samples: 10
  perturbations:
    pitch0_rad: !Uniform {min: -5, max: 5}
