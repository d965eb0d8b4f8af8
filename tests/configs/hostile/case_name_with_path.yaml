# expect: cases[0].name = /../../../../ESCAPED. Violated constraint: no slash
cases:
  - {name: "/../../../../ESCAPED"}
