# expect: success.pitch_tolerance_rad = 6. Violated constraint: 0 < pitch_tolerance_rad < pi/2 (from pi/2 on, a level vehicle passes
# Degrees typed as radians: a tolerance of 6 rad accepts any pitch at contact (issue 26, item 5).
success:
  pitch_tolerance_rad: 6
