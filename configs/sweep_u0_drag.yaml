# yaml-language-server: $schema=../docs/study.schema.json
# Sweep ΔU0 × drag for GTC, Mod and TVLQR: how unmodelled drag (docs/disturbances.md) moves the
# band of initial speeds that perch. Each grid point an inner Monte Carlo of 16 samples over the
# remaining error in W0 (uniform +-0.05 m/s), the same 16 draws at every point.
# `perch sweep configs/sweep_u0_drag.yaml [--adaptive]`.
name: sweep_u0_drag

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
  - name: LQR
    type: tvlqr
    indexing: time

monte_carlo:                   # the inner design of each grid point (swept targets are left out)
  seed: 20261212
  sampler: pseudo_random
  perturbations:
    w0_mps: !Uniform {min: -0.05, max: 0.05}

sweep:
  axes:
    - {target: u0_mps, min: -0.3, max: 0.6, points: 33}
    - {target: drag_coefficient_Nspm, min: 0.0, max: 0.12, points: 33}
  inner_samples: 16
  refinement_levels: 3
  refine_halfwidth: 0.1
