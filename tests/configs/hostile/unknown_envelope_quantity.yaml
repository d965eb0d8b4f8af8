# expect: unknown key gate.envelope_tolerances.nonsense (known keys here: 
gate:
  envelope_tolerances:
    nonsense: {q05: 0.1}
