# yaml-language-server: $schema=../docs/study.schema.json
# paper_mc with the values perch tune found (tune.json) for: GTC Mod LQR LQR-x. Run it with: perch mc configs/paper_mc_tuned.yaml (regenerate: sh configs/make_tuned.sh)
name: paper_mc_tuned
vehicle:
  mass_kg: 0.235
  inertia_kgm2: 0.002
  arm_length_m: 0.075
  gravity_mps2: 9.82
  thrust_coefficient_Ns2: 0.0015
  moment_coefficient_Nms2: 2e-04
  motor_gain_per_s: 20
  max_thrust_ratio: 1.8
  min_thrust_ratio: 0
plan:
  time_scale: 2
  pitch_profile: cubic
  speed_specification: initial_speed
  initial_speed_mps: 3
  contact_speed_mps: 0.66
  wall_x_m: 0
  target_z_m: 0
  mechanism_offset_m: 0
  table_intervals: 2000
simulation:
  max_time_s: 1
  floor_z_m: -1
  initial_rotors: plan
  trace_interval_s: 0.001
  max_wall_seconds: 0
  solver:
    method: adams
    relative_tolerance: 1e-06
    absolute_tolerance: 1e-08
    max_steps: 20000
    max_order: 4
    nonlinear_convergence_coefficient: 0.33
    restart_at_plan_end: true
    linear_solver: dense
    jacobian: analytic
success:
  min_normal_speed_mps: 0.3
  max_normal_speed_mps: 1.2
  max_tangential_speed_mps: 0.2
  pitch_tolerance_rad: 0.1
  max_pitch_rate_radps: 2
  height_tolerance_m: 0.05
  max_contact_time_s: 0.6
flight_computer:
  rate_hz: 0
  pose_delay_s: 0
  noise:
    x_m: 0
    z_m: 0
    pitch_rad: 0
    u_mps: 0
    w_mps: 0
    q_radps: 0
controllers:
  - name: GTC
    type: gtc
    flight_computer:
      rate_hz: 0
      pose_delay_s: 0
      noise:
        x_m: 0
        z_m: 0
        pitch_rad: 0
        u_mps: 0
        w_mps: 0
        q_radps: 0
    mixer: per_rotor_clip
    position_gain_Npm: 12.841574839321641
    velocity_gain_Nspm: 2.4706725327829018
    pitch_gain_Nmprad: 0.3988283896922901
    pitch_rate_gain_Nmsprad: 0.0900893134612883
    pitch_command: thrust_direction
    acceleration_feedforward: true
    pitch_accel_feedforward: true
    lag_compensation: true
  - name: Mod
    type: mod
    flight_computer:
      rate_hz: 0
      pose_delay_s: 0
      noise:
        x_m: 0
        z_m: 0
        pitch_rad: 0
        u_mps: 0
        w_mps: 0
        q_radps: 0
    mixer: per_rotor_clip
    position_gain_Npm: 8.06733910765991
    velocity_gain_Nspm: 3.1466716149705176
    pitch_gain_Nmprad: 0.40623816332346363
    pitch_rate_gain_Nmsprad: 0.10125046983039807
    pitch_command: thrust_direction
    acceleration_feedforward: true
    pitch_accel_feedforward: true
    lag_compensation: true
  - name: LQR
    type: tvlqr
    flight_computer:
      rate_hz: 0
      pose_delay_s: 0
      noise:
        x_m: 0
        z_m: 0
        pitch_rad: 0
        u_mps: 0
        w_mps: 0
        q_radps: 0
    mixer: per_rotor_clip
    indexing: time
    terminal_cost: infinite_horizon
    x_error_m: 0.014046698519890098
    z_error_m: 0.0657325622540913
    pitch_error_rad: 0.2484708823441558
    u_error_mps: 0.22906989642912495
    w_error_mps: 0.2650487425794455
    q_error_radps: 0.2966467569339112
    thrust_deviation_N: 0.5039718154024939
    moment_deviation_Nm: 0.05
    terminal_weight_scale: 10
    gain_intervals: 400
    lag_compensation: true
    max_relative_tolerance: 2.5e-07
  - name: LQR-x
    type: tvlqr
    flight_computer:
      rate_hz: 0
      pose_delay_s: 0
      noise:
        x_m: 0
        z_m: 0
        pitch_rad: 0
        u_mps: 0
        w_mps: 0
        q_radps: 0
    mixer: per_rotor_clip
    indexing: position
    terminal_cost: infinite_horizon
    x_error_m: 0.24999999999999994
    z_error_m: 0.058644194495230985
    pitch_error_rad: 0.24999999999999994
    u_error_mps: 0.08467295496862626
    w_error_mps: 0.18037663120736758
    q_error_radps: 0.6559561855715187
    thrust_deviation_N: 0.46012896284655935
    moment_deviation_Nm: 0.05
    terminal_weight_scale: 10
    gain_intervals: 400
    lag_compensation: true
    max_relative_tolerance: 2.5e-07
monte_carlo:
  samples: 10000
  seed: 20261212
  sampler: pseudo_random
  perturbations:
    z0_m:
      distribution: uniform
      min: -0.03
      max: 0.03
    u0_mps:
      distribution: uniform
      min: -0.3
      max: 0.3
    w0_mps:
      distribution: uniform
      min: -0.3
      max: 0.3
tune:
  parameters:
    {}
  relative_min: 0.2
  relative_max: 5
  training_samples: 1000
  validation_samples: 10000
  seed: 16
  validation_seed: 17
  max_evaluations: 400
  algorithm: direct_l+bobyqa
  global_fraction: 0.7
  temperature: 0.05
  no_contact_margin: -1
  margin_scale: envelope
