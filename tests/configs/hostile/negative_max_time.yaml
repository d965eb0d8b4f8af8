# expect: simulation.max_time_s
simulation:
  max_time_s: -1
