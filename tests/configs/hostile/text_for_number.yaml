# expect: plan.time_scale
plan:
  time_scale: fast
