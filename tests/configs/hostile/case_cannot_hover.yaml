# expect: case heavy: its plant cannot hover, so the case could only fail: plant.max_thrust_ratio
cases:
  - {name: heavy, mass_kg: 0.3}
