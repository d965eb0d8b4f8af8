# yaml-language-server: $schema=../../../docs/study.schema.json
# The example plugin's study (README.md beside it): the two laws of example_controllers.cc, loaded
# from the library the example's own build writes, against the shipped Mod on the same samples.
# `cmake -S . -B build -DCMAKE_PREFIX_PATH=PREFIX && cmake --build build` writes build/example_pid.so;
# the path below is relative to this file.
name: example_pid

plugins: [build/example_pid.so]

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
  - name: PD                   # the plugin's law without memory, its gains given
    type: example_pd
    pitch_gain_Nmprad: 0.8
    pitch_rate_gain_Nmsprad: 0.064
  - name: PID                  # the plugin's law with memory, at its defaults: the gate judges them
    type: example_pid
  - name: Mod                  # a shipped law for comparison
    type: mod

# Small errors in the initial attitude and velocity and a dispersed inertia: the pitch laws fly the
# plan's thrust with no position feedback, so many of these samples fail for them (a failure to
# replay), none for Mod.
monte_carlo:
  samples: 400
  seed: 20261222
  sampler: pseudo_random
  perturbations:
    pitch0_rad: !Uniform {min: -0.1, max: 0.1}
    q0_radps: !Uniform {min: -0.5, max: 0.5}
    u0_mps: !Uniform {min: -0.05, max: 0.05}
    w0_mps: !Uniform {min: -0.05, max: 0.05}
    inertia_kgm2: !Normal {mean: 0, stddev: 0.1, scale: relative}

# `perch sweep`: PID's success rate over its integral gain, 64 samples of the errors above per point.
sweep:
  axes:
    - {target: controllers.PID.integral_gain_Nmprads, min: 0, max: 8, points: 9}
  inner_samples: 64

# `perch tune --controller PID`: its pitch and integral gains, a small budget.
tune:
  parameters:
    pitch_gain_Nmprad: {min: 0.2, max: 2.0}
    integral_gain_Nmprads: {min: 0.5, max: 10}
  training_samples: 200
  validation_samples: 400
  max_evaluations: 30

# `perch gate`: a significant loss of success (one-sided exact McNemar at 1 %) or a contact
# quantile moving toward its bound by more than these fails the gate.
gate:
  significance: 0.01
  max_success_rate_drop: 0.0
  max_solver_failure_increase: 0
  envelope_tolerances:
    pitch_rad: {q05: 0.03, q95: 0.03}
    time_s: {q95: 0.02}
