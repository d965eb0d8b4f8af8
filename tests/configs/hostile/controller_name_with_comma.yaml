# expect: controllers[0].name
controllers:
  - {name: 'GTC,evil', type: gtc}
