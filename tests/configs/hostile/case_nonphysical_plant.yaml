# expect: case hollow: its plant is not physical: plant.inertia_kgm2 = -0.001. Violated constraint: inertia_kgm2 > 0
cases:
  - {name: fine, u0_mps: 0.1}
  - {name: hollow, inertia_kgm2: -0.003}
