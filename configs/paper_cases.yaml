# yaml-language-server: $schema=../docs/study.schema.json
# The paper's seven cases (Table 2), read as errors on the planned initial state: U0 = 3 m/s,
# W0 solved so that W = 0 at contact. "Perching trajectory generation and control for perching
# maneuvering with quadrotor" (Sun, Chang, Bai), sections 2-4. Every key not given here takes the
# default documented in docs/model.md; `perch validate configs/paper_cases.yaml` prints them all.
name: paper_cases

vehicle:                       # Table 1, with section 3.3's rotor limit
  mass_kg: 0.235
  inertia_kgm2: 0.002
  arm_length_m: 0.075          # centre of mass to rotor (the moment arm)
  gravity_mps2: 9.82
  thrust_coefficient_Ns2: 0.0015
  moment_coefficient_Nms2: 0.0002
  motor_gain_per_s: 20
  max_thrust_ratio: 1.8        # per-rotor maximum thrust / hover thrust
  min_thrust_ratio: 0.0

plan:
  time_scale: 2.0              # S: T_est = S * sqrt(pi / beta_max)
  pitch_profile: cubic
  speed_specification: initial_speed
  initial_speed_mps: 3.0
  wall_x_m: 0.0
  target_z_m: 0.0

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

cases:
  - name: Case0                # nominal
  - name: Case1
    u0_mps: 0.2
  - name: Case2
    u0_mps: -0.2
  - name: Case3
    w0_mps: 0.2
  - name: Case4
    w0_mps: -0.2
  - name: Case5
    z0_m: 0.02
  - name: Case6
    z0_m: -0.02
