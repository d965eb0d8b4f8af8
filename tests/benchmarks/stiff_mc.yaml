# The stiff variant of configs/paper_mc.yaml for perch_benchmark (docs/performance.md): motors 20x
# faster than the paper's (k_m = 400 1/s instead of 20) and gains for a 40 rad/s attitude loop and
# a 10 rad/s position loop (the paper's: 15 and 5), so the closed loop has a fast motor mode beside
# the slow flight. Same plan and perturbations otherwise.
name: paper_mc_stiff

vehicle:
  mass_kg: 0.235
  inertia_kgm2: 0.002
  arm_length_m: 0.075
  gravity_mps2: 9.82
  thrust_coefficient_Ns2: 0.0015
  motor_gain_per_s: 400          # 1/s
  max_thrust_ratio: 1.8

plan:
  time_scale: 2.0
  pitch_profile: cubic
  initial_speed_mps: 3.0

controllers:
  - name: GTC
    type: gtc
    position_gain_Npm: 23.5          # m omega_p^2, omega_p = 10 rad/s
    velocity_gain_Nspm: 4.7          # 2 zeta m omega_p, zeta = 1
    pitch_gain_Nmprad: 3.2           # I omega_a^2, omega_a = 40 rad/s
    pitch_rate_gain_Nmsprad: 0.128   # 2 zeta I omega_a, zeta = 0.8
  - name: Mod
    type: mod
    position_gain_Npm: 23.5
    velocity_gain_Nspm: 4.7
    pitch_gain_Nmprad: 3.2
    pitch_rate_gain_Nmsprad: 0.128

monte_carlo:
  samples: 256
  seed: 20261212
  sampler: pseudo_random
  perturbations:
    u0_mps: !Uniform {min: -0.3, max: 0.3}
    w0_mps: !Uniform {min: -0.3, max: 0.3}
    z0_m: !Uniform {min: -0.03, max: 0.03}
