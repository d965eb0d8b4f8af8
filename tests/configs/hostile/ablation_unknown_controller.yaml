# expect: ablation.controller = LQR. Violated constraint: one of the study's controllers (GTC, Mod)
controllers: [{name: GTC, type: gtc}, {name: Mod, type: mod}]
ablation:
  controller: LQR
