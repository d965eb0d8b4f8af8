# expect: plan.wall_x_m = 1e+300. Violated constraint: -100 <= wall_x_m <= 100
plan:
  wall_x_m: 1e300
