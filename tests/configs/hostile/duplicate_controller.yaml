# expect: controllers[1].name
controllers:
  - {name: A, type: gtc}
  - {name: A, type: mod}
