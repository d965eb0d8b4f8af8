# yaml-language-server: $schema=../docs/study.schema.json
# Sweep ΔU0 × Δz0 for GTC, Mod and the two TVLQR variants: the paper's vehicle, plan and controllers
# (as configs/paper_mc.yaml), each grid point an inner Monte Carlo of 16 samples over the
# remaining error in W0 (uniform +-0.05 m/s), the same 16 draws at every point.
# `perch sweep configs/sweep_u0_z0.yaml [--adaptive]`.
name: sweep_u0_z0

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

monte_carlo:                   # the inner design of each grid point (swept targets are left out)
  seed: 20261212
  sampler: pseudo_random
  perturbations:
    w0_mps: !Uniform {min: -0.05, max: 0.05}

sweep:
  axes:
    - {target: u0_mps, min: -0.15, max: 0.15, points: 33}
    - {target: z0_m, min: -0.2, max: 0.2, points: 33}
  inner_samples: 16            # 0 would make each point one deterministic run
  refinement_levels: 3         # --adaptive: coarse grid of every 8th point, refined 3 times
  refine_halfwidth: 0.1        # and refined where a point's 95 % Wilson half-width exceeds 0.1
  seed_with_sensitivities: true  # and where the boundary linearised from the sensitivities passes
                               # (docs/sensitivity.md, "Seeding adaptive sweeps")
