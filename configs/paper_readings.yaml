# yaml-language-server: $schema=../docs/study.schema.json
# The four readings of the paper's two controllers: the attitude command (section 4.1's GTC after
# Lee et al., thrust_direction, or the plan's pitch, planned) times the mixer (section 2's
# per-rotor clip, or moment_first), for GTC and Mod. The vehicle, plan, cases and error box are
# those of configs/paper_cases.yaml and configs/paper_mc.yaml; docs/reproduction.md tabulates
# `perch cases` and `perch mc` on this file against the paper's Table 3.
name: paper_readings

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

controllers:                   # the defaults (thrust_direction, per_rotor_clip) first
  - {name: GTC, type: gtc}
  - {name: Mod, type: mod}
  - {name: GTC-planned, type: gtc, pitch_command: planned}
  - {name: Mod-planned, type: mod, pitch_command: planned}
  - {name: GTC-mf, type: gtc, mixer: moment_first}
  - {name: Mod-mf, type: mod, mixer: moment_first}
  - {name: GTC-planned-mf, type: gtc, pitch_command: planned, mixer: moment_first}
  - {name: Mod-planned-mf, type: mod, pitch_command: planned, mixer: moment_first}

cases:                         # Table 2
  - name: Case0
  - {name: Case1, u0_mps: 0.2}
  - {name: Case2, u0_mps: -0.2}
  - {name: Case3, w0_mps: 0.2}
  - {name: Case4, w0_mps: -0.2}
  - {name: Case5, z0_m: 0.02}
  - {name: Case6, z0_m: -0.02}

monte_carlo:                   # the default study's error box and seed
  samples: 10000
  seed: 20261212
  sampler: pseudo_random
  perturbations:
    u0_mps: !Uniform {min: -0.3, max: 0.3}
    w0_mps: !Uniform {min: -0.3, max: 0.3}
    z0_m: !Uniform {min: -0.03, max: 0.03}
