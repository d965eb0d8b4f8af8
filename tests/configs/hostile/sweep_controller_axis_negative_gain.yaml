# expect: sweep.axes[0].target = controllers.Mod.position_gain_Npm at grid value -2 (point 0): the controller refuses it
controllers: [{name: GTC, type: gtc}, {name: Mod, type: mod}]
sweep:
  axes:
    - {target: controllers.Mod.position_gain_Npm, min: -2, max: 10, points: 5}
