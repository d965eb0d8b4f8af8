# expect: controllers[0].type
controllers:
  - {name: X, type: pid_of_doom}
