# expect: simulation.solver.max_steps
simulation:
  solver:
    max_steps: 0
