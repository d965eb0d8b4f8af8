# yaml-language-server: $schema=../docs/study.schema.json
# The default study (`perch` with no arguments runs this file, embedded at build time): the
# paper's vehicle, plan and controllers under uniform initial errors in U0, W0 and z0, each
# sample run through GTC and Mod with the same errors (common random numbers).
name: paper_mc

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
  - name: GTC
    type: gtc
  - name: Mod
    type: mod
  - name: LQR                  # time-varying LQR about the plan (beyond the paper)
    type: tvlqr
    indexing: time
  - name: LQR-x                # the same, indexed by position as Mod is
    type: tvlqr
    indexing: position

monte_carlo:
  samples: 10000
  seed: 20261212
  sampler: pseudo_random
  perturbations:
    u0_mps: !Uniform {min: -0.3, max: 0.3}
    w0_mps: !Uniform {min: -0.3, max: 0.3}
    z0_m: !Uniform {min: -0.03, max: 0.03}
