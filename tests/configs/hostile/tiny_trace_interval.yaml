# expect: simulation.trace_interval_s = 1e-300. Violated constraint: max_time_s / 1e6 <= trace_interval_s
simulation:
  trace_interval_s: 1e-300
