# expect: monte_carlo.perturbations.drag_coefficient_Nspm.scale = relative with the nominal drag_coefficient_Nspm = 0. Violated constraint: nominal value > 0
# The nominal drag is 0: a fraction of it would disperse nothing.
monte_carlo:
  perturbations:
    drag_coefficient_Nspm: !Normal {mean: 0, stddev: 0.5, scale: relative}
