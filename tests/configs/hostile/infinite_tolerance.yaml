# expect: simulation.solver.relative_tolerance
simulation:
  solver:
    relative_tolerance: .inf
