# yaml-language-server: $schema=../docs/study.schema.json
# The project's own regression gate (`perch gate`, docs/gate.md): paper_mc's vehicle, plan and
# initial-error perturbations, 2000 samples with a fixed seed, each through the shipped GTC and Mod
# (common random numbers). .ci/gate.sh compares a run with configs/baselines/gate.json.
# The baseline's study hash covers everything here except `name`, `controllers` and `gate`: change
# the controllers and the gate judges them; change anything else and the baseline must be rebuilt.
name: gate

vehicle:                       # Table 1, with section 3.3's rotor limit (as configs/paper_mc.yaml)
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

monte_carlo:
  samples: 2000
  seed: 20261212
  sampler: pseudo_random
  perturbations:
    u0_mps: !Uniform {min: -0.3, max: 0.3}
    w0_mps: !Uniform {min: -0.3, max: 0.3}
    z0_m: !Uniform {min: -0.03, max: 0.03}

gate:
  significance: 0.01              # one-sided level of the success-rate tests
  max_success_rate_drop: 0.0      # any significant drop fails
  max_solver_failure_increase: 0
  envelope_tolerances:            # how much worse (toward the nearest success bound) a contact quantile may get, in its unit
    u_mps: {q05: 0.05, q50: 0.03, q95: 0.05}
    w_mps: {q05: 0.05, q95: 0.05}
    pitch_rad: {q05: 0.03, q95: 0.03}
    z_m: {q05: 0.01, q95: 0.01}
    time_s: {q95: 0.02}
