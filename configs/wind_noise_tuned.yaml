# yaml-language-server: $schema=../docs/study.schema.json
# configs/wind_noise.yaml's laws with and without the disturbance observer, each at its own tuned
# gains (regenerate: sh configs/make_wind_noise_tuned.sh); perch mc configs/wind_noise_tuned.yaml
# judges them on 10000 samples the tuner never saw. docs/disturbances.md has the table.
name: wind_noise_tuned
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
    relative_tolerance: 1e-08
    absolute_tolerance: 1e-08
    max_steps: 100000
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
  rate_hz: 500
  pose_delay_s: 0.004
  noise:
    x_m: 0.002
    z_m: 0.002
    pitch_rad: 0.01
    u_mps: 0.02
    w_mps: 0.02
    q_radps: 0.05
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
  position_gain_Npm: 17.70462231963486
  velocity_gain_Nspm: 8.871113350980101
  pitch_gain_Nmprad: 0.3260699528121962
  pitch_rate_gain_Nmsprad: 0.30000000000000004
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
  position_gain_Npm: 4.252789428049662
  velocity_gain_Nspm: 9.87
  pitch_gain_Nmprad: 0.21370441179651767
  pitch_rate_gain_Nmsprad: 0.30000000000000004
  pitch_command: thrust_direction
  acceleration_feedforward: true
  pitch_accel_feedforward: true
  lag_compensation: true
- name: GTC-500Hz
  type: gtc
  flight_computer:
    rate_hz: 500
    pose_delay_s: 0.004
    noise:
      x_m: 0.002
      z_m: 0.002
      pitch_rad: 0.01
      u_mps: 0.02
      w_mps: 0.02
      q_radps: 0.05
  mixer: per_rotor_clip
  position_gain_Npm: 11.274955150809747
  velocity_gain_Nspm: 5.47804853557079
  pitch_gain_Nmprad: 0.3477990108879028
  pitch_rate_gain_Nmsprad: 0.10956110432739667
  pitch_command: thrust_direction
  acceleration_feedforward: true
  pitch_accel_feedforward: true
  lag_compensation: true
- name: Mod-500Hz
  type: mod
  flight_computer:
    rate_hz: 500
    pose_delay_s: 0.004
    noise:
      x_m: 0.002
      z_m: 0.002
      pitch_rad: 0.01
      u_mps: 0.02
      w_mps: 0.02
      q_radps: 0.05
  mixer: per_rotor_clip
  position_gain_Npm: 2.10224359704115
  velocity_gain_Nspm: 6.188531747370919
  pitch_gain_Nmprad: 0.2238913457577143
  pitch_rate_gain_Nmsprad: 0.23939094144123427
  pitch_command: thrust_direction
  acceleration_feedforward: true
  pitch_accel_feedforward: true
  lag_compensation: true
- name: GTC-DOB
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
  position_gain_Npm: 10.633307265214057
  velocity_gain_Nspm: 2.4346218943494122
  pitch_gain_Nmprad: 0.5507266212607285
  pitch_rate_gain_Nmsprad: 0.10463762276887614
  pitch_command: thrust_direction
  acceleration_feedforward: true
  pitch_accel_feedforward: true
  lag_compensation: true
  disturbance_observer_radps: 59.999999999999986
- name: Mod-DOB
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
  position_gain_Npm: 3.8846985561974945
  velocity_gain_Nspm: 1.8532727140882026
  pitch_gain_Nmprad: 0.7193329223150643
  pitch_rate_gain_Nmsprad: 0.0750741678414724
  pitch_command: thrust_direction
  acceleration_feedforward: true
  pitch_accel_feedforward: true
  lag_compensation: true
  disturbance_observer_radps: 59.999999999999986
- name: GTC-DOB-500Hz
  type: gtc
  flight_computer:
    rate_hz: 500
    pose_delay_s: 0.004
    noise:
      x_m: 0.002
      z_m: 0.002
      pitch_rad: 0.01
      u_mps: 0.02
      w_mps: 0.02
      q_radps: 0.05
  mixer: per_rotor_clip
  position_gain_Npm: 9.234221585247047
  velocity_gain_Nspm: 2.215678958431255
  pitch_gain_Nmprad: 0.5388937594121457
  pitch_rate_gain_Nmsprad: 0.09092280192239803
  pitch_command: thrust_direction
  acceleration_feedforward: true
  pitch_accel_feedforward: true
  lag_compensation: true
  disturbance_observer_radps: 11.153441410380703
- name: Mod-DOB-500Hz
  type: mod
  flight_computer:
    rate_hz: 500
    pose_delay_s: 0.004
    noise:
      x_m: 0.002
      z_m: 0.002
      pitch_rad: 0.01
      u_mps: 0.02
      w_mps: 0.02
      q_radps: 0.05
  mixer: per_rotor_clip
  position_gain_Npm: 2.554882650706577
  velocity_gain_Nspm: 5.410049859478193
  pitch_gain_Nmprad: 0.2465065056211689
  pitch_rate_gain_Nmsprad: 0.24172618344212904
  pitch_command: thrust_direction
  acceleration_feedforward: true
  pitch_accel_feedforward: true
  lag_compensation: true
  disturbance_observer_radps: 2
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
    motor_gain_per_s:
      distribution: truncated_normal
      mean: 0
      stddev: 2
      min: -6
      max: 6
    thrust_coefficient_Ns2:
      distribution: truncated_normal
      mean: 0
      stddev: 7.5e-05
      min: -0.000225
      max: 0.000225
    drag_coefficient_Nspm: 0.047
    wind_u_mps:
      distribution: uniform
      min: -0.5
      max: 0.5
    wind_w_mps:
      distribution: uniform
      min: -0.25
      max: 0.25
    gust_u_mps:
      distribution: uniform
      min: -1
      max: 1
    gust_w_mps:
      distribution: uniform
      min: -0.5
      max: 0.5
    gust_start_s:
      distribution: uniform
      min: 0
      max: 0.3
    gust_duration_s:
      distribution: uniform
      min: 0.05
      max: 0.2
