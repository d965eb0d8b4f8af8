# yaml-language-server: $schema=../docs/study.schema.json
# How flat is Mod's optimum: its success rate over its position gain k_p x pitch gain k_theta, each
# grid point an inner Monte Carlo of 128 samples of the default study's error box (configs/paper_mc.yaml:
# U0, W0 uniform +-0.3 m/s, z0 +-0.03 m), the same 128 draws at every point. A sweep axis over a
# controller option takes absolute values and changes only that variant; the map marks Mod's own
# values of the two gains (the point this study names): Mod's tuned gains of configs/paper_mc_tuned.yaml
# (perch tune, docs/tuning.md), at the centre of the grid.
# `perch sweep configs/sweep_gains_mod.yaml [--adaptive]`.
name: sweep_gains_mod

vehicle:                       # Table 1, with section 3.3's rotor limit
  mass_kg: 0.235
  inertia_kgm2: 0.002
  arm_length_m: 0.075
  gravity_mps2: 9.82
  thrust_coefficient_Ns2: 0.0015
  motor_gain_per_s: 20
  max_thrust_ratio: 1.8

plan:
  time_scale: 2.0
  pitch_profile: cubic
  initial_speed_mps: 3.0

controllers:
  - name: Mod                  # the gains the map marks: Mod's tuned gains (configs/paper_mc_tuned.yaml)
    type: mod
    position_gain_Npm: 8.06733910765991
    velocity_gain_Nspm: 3.1466716149705176
    pitch_gain_Nmprad: 0.40623816332346363
    pitch_rate_gain_Nmsprad: 0.10125046983039807

monte_carlo:                   # the inner design of each grid point: the default study's error box
  seed: 20261212
  sampler: pseudo_random
  perturbations:
    u0_mps: !Uniform {min: -0.3, max: 0.3}
    w0_mps: !Uniform {min: -0.3, max: 0.3}
    z0_m: !Uniform {min: -0.03, max: 0.03}

sweep:
  axes:
    - {target: controllers.Mod.position_gain_Npm, min: 0.0673391, max: 16.0673391, points: 33}
    - {target: controllers.Mod.pitch_gain_Nmprad, min: 0.00623816, max: 0.80623816, points: 33}
  inner_samples: 128
  refinement_levels: 3         # --adaptive: coarse grid of every 8th point, refined 3 times
  refine_halfwidth: 0.1
  seed_with_sensitivities: true  # no sensitivities to gains: the plain rule refines, with a notice
