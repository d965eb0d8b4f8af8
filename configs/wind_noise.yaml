# yaml-language-server: $schema=../docs/study.schema.json
# Beyond the paper: the default study's vehicle, plan, controllers and initial errors, with dispersed
# motors (lag constant and thrust coefficient), flown in wind
# (a steady wind plus one 1-cosine gust, acting through a linear drag the plan and the controllers
# do not model) by GTC, Mod and time-indexed TVLQR twice each: on the paper's idealised continuous
# controller and on a 500 Hz flight computer with zero-order hold, a 4 ms pose delay and sensor
# noise. Every sample runs all six with the same errors, wind and noise (common random numbers), so
# the report's paired table gives each effect on its own. `perch mc configs/wind_noise.yaml`.
name: wind_noise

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

simulation:
  solver:
    max_steps: 100000          # a discrete run stops at each of its ~250 ticks (3-4 steps per tick)
    relative_tolerance: 1.0e-8     # for the continuous TVLQR; the 500 Hz GTC and Mod meet 1e-4 m/s at the default 1e-6 (docs/performance.md)

flight_computer:               # every controller's, unless an entry has its own
  rate_hz: 500                 # zero-order hold between ticks
  pose_delay_s: 0.004          # x, z and pitch (an external or vision pose system's latency)
  noise:                       # standard deviations per tick, white and Gaussian
    x_m: 0.002
    z_m: 0.002
    pitch_rad: 0.01
    u_mps: 0.02
    w_mps: 0.02
    q_radps: 0.05              # a MEMS gyro's ~0.005 rad/s/sqrt(Hz) over a 250 Hz band

controllers:
  - name: GTC
    type: gtc
    flight_computer: {rate_hz: 0}   # the paper's continuous, noise-free law
  - name: Mod
    type: mod
    flight_computer: {rate_hz: 0}
  - name: LQR
    type: tvlqr
    indexing: time
    flight_computer: {rate_hz: 0}
  - name: GTC-500Hz
    type: gtc
  - name: Mod-500Hz
    type: mod
  - name: LQR-500Hz
    type: tvlqr
    indexing: time

cases:                         # `perch cases configs/wind_noise.yaml`: the nominal start in still air, with drag, and in a gust
  - {name: still}
  - {name: drag, drag_coefficient_Nspm: 0.047}
  - {name: gust, drag_coefficient_Nspm: 0.047, gust_u_mps: 1.0, gust_start_s: 0.1, gust_duration_s: 0.1}

monte_carlo:
  samples: 2000
  seed: 20261212
  sampler: pseudo_random
  perturbations:
    u0_mps: !Uniform {min: -0.3, max: 0.3}
    w0_mps: !Uniform {min: -0.3, max: 0.3}
    z0_m: !Uniform {min: -0.03, max: 0.03}
    motor_gain_per_s: !TruncatedGaussian {mean: 0, stddev: 2, min: -6, max: 6}           # k_m 20 1/s +-10 % (1 sigma)
    thrust_coefficient_Ns2: !TruncatedGaussian {mean: 0, stddev: 7.5e-5, min: -2.25e-4, max: 2.25e-4}  # C_F +-5 %
    drag_coefficient_Nspm: 0.047            # D/m = 0.2 1/s: a small quadrotor's rotor drag (docs/model.md)
    wind_u_mps: !Uniform {min: -0.5, max: 0.5}
    wind_w_mps: !Uniform {min: -0.25, max: 0.25}
    gust_u_mps: !Uniform {min: -1.0, max: 1.0}
    gust_w_mps: !Uniform {min: -0.5, max: 0.5}
    gust_start_s: !Uniform {min: 0.0, max: 0.3}
    gust_duration_s: !Uniform {min: 0.05, max: 0.2}
