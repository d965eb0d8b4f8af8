# expect: vehicle.arm_length_m
vehicle:
  arm_length_m: true
