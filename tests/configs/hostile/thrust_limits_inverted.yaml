# expect: vehicle.min_thrust_ratio
vehicle:
  min_thrust_ratio: 2.5
  max_thrust_ratio: 1.5
