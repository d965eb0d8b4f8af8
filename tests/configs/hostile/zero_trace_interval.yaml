# expect: simulation.trace_interval_s
simulation:
  trace_interval_s: 0
