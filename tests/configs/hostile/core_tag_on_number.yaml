# expect: vehicle.mass_kg = !!str 0.3: a YAML tag where none is allowed
vehicle:
  mass_kg: !!str 0.3
