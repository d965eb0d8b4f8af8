# expect: vehicle.inertia_kgm2
vehicle:
  inertia_kgm2: .nan
