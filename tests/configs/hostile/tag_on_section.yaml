# expect: vehicle = !Uniform a map: a YAML tag where none is allowed
vehicle: !Uniform {mass_kg: 0.3}
