# expect: success.pitch_tolerance_rad
success:
  pitch_tolerance_rad: -0.1
