# expect: case tilted pitch0_rad = 5. Violated constraint: |pitch0_rad| < pi/2
cases:
  - {name: tilted, pitch0_rad: 5}
