# expect: tune.parameters is a list. Expected a map
tune:
  parameters: [position_gain_Npm, velocity_gain_Nspm]
