# expect: tune.validation_seed = 5. Violated constraint: validation_seed != seed
tune:
  seed: 5
  validation_seed: 5
