# expect: sweep.axes[0].target = controllers.Mod.position_gain. Violated constraint: position_gain is a numeric option of Mod
controllers: [{name: GTC, type: gtc}, {name: Mod, type: mod}]
sweep:
  axes:
    - {target: controllers.Mod.position_gain, min: 2, max: 10, points: 5}
