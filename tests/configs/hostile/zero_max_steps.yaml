# expect: max_steps = 0
simulation:
  solver:
    max_steps: 0
