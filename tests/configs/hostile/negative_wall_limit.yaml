# expect: simulation.max_wall_seconds
simulation:
  max_wall_seconds: -1
