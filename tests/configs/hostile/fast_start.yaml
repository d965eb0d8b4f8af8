# expect: plan.initial_speed_mps = 1e+300. Violated constraint: initial_speed_mps <= 50
plan:
  initial_speed_mps: 1e300
