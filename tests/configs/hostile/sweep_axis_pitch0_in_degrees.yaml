# expect: sweep.axes[0] (pitch0_rad over [min, max]) = Uniform{min: -10, max: 10} reaches [-10, 10] rad. Violated constraint: |pitch0_rad| < pi/2
sweep:
  axes:
    - {target: pitch0_rad, min: -10, max: 10, points: 5}
