# expect: cases[0].name = a,b. Violated constraint
cases:
  - {name: "a,b"}
