# expect: cases[0].name = a\x00b. Violated constraint
cases:
  - {name: "a\0b"}
