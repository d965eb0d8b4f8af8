# A study with controllers that have memory (issue 27), for the determinism tests of their records:
# GTC without memory, GTC with a disturbance observer (2 continuous states) and Mod with one on a
# noisy 500 Hz flight computer (the same 2 as discrete states), in wind and a gust so the observers
# have something to estimate. records.csv ends in the columns controller_observer_x_N and
# controller_observer_z_N, empty on GTC's rows. Small: 8000 samples run in about 4 s on 2 threads.
name: stateful_mc

simulation:
  solver:
    max_steps: 100000          # a discrete run stops at each of its ~250 ticks

controllers:
  - name: GTC
    type: gtc
  - name: GTC-DOB
    type: gtc
    disturbance_observer_radps: 10
  - name: Mod-DOB-500Hz
    type: mod
    disturbance_observer_radps: 10
    flight_computer:
      rate_hz: 500
      pose_delay_s: 0.004
      noise: {x_m: 0.002, z_m: 0.002, pitch_rad: 0.01, u_mps: 0.02, w_mps: 0.02, q_radps: 0.05}

cases:
  - {name: gust, drag_coefficient_Nspm: 0.047, gust_u_mps: 1.0, gust_start_s: 0.1, gust_duration_s: 0.1}

monte_carlo:
  samples: 200
  seed: 20261222
  sampler: pseudo_random
  perturbations:
    u0_mps: !Uniform {min: -0.3, max: 0.3}
    w0_mps: !Uniform {min: -0.3, max: 0.3}
    z0_m: !Uniform {min: -0.03, max: 0.03}
    drag_coefficient_Nspm: 0.047
    wind_u_mps: !Uniform {min: -0.5, max: 0.5}
    gust_u_mps: !Uniform {min: -1.0, max: 1.0}
    gust_start_s: !Uniform {min: 0.0, max: 0.3}
    gust_duration_s: !Uniform {min: 0.05, max: 0.2}
