# expect: tune.parameters.position_gain_Npm.scale = exp. Violated constraint: one of log, linear
tune:
  parameters:
    position_gain_Npm: {min: 1, max: 20, scale: exp}
