# expect: the plan starts at z = -0.4752846
simulation:
  floor_z_m: 0
