# expect: duplicate key success.max_normal_speed_mps
success:
  max_normal_speed_mps: 1.0
  max_normal_speed_mps: 2.0
