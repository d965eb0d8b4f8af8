# expect: vehicle.mass_kg = "0.235" (quoted, so text). Expected a number: write it unquoted
vehicle:
  mass_kg: '0.235'
