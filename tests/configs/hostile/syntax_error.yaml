# expect: YAML syntax error
vehicle: {mass_kg: 1.2
plan: [
