# expect: sweep.axes[0] (motor_gain_per_s over [min, max]) = Uniform{min: -40, max: -20}: every value leaves no physical plant
monte_carlo:
  samples: 10
  perturbations:
    u0_mps: !Uniform {min: -0.1, max: 0.1}
sweep:
  axes:
    - {target: motor_gain_per_s, min: -40, max: -20, points: 9}
