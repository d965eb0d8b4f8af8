# expect: unknown key gate.envelope_tolerances.nonsense (known keys here: u_mps, w_mps, pitch_rad, q_radps, z_m, time_s)
gate:
  envelope_tolerances:
    nonsense: {q05: 0.1}
