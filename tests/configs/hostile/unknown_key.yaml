# expect: vehicle.mas_kg
vehicle:
  mas_kg: 1.2
