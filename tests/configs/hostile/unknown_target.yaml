# expect: wind_mps
monte_carlo:
  perturbations:
    wind_mps: 0.1
