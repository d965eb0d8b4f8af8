# expect: vehicle.mass_kg
vehicle:
  mass_kg: -1
