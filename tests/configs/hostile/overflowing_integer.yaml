# expect: simulation.solver.max_steps
simulation:
  solver:
    max_steps: 99999999999999999999999999
