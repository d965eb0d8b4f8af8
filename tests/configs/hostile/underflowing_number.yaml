# expect: vehicle.mass_kg = 1e-400. The number underflows
vehicle:
  mass_kg: 1e-400
