# expect: cases[0].name = a\xc2\x85b. Violated constraint: no slash, backslash, comma, quote or control character
cases:
  - {name: "a\u0085b"}
