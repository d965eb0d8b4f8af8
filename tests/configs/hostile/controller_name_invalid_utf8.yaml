# expect: controllers[0].name = G\xc3(C. Violated constraint: valid UTF-8
controllers: [{name: "GÃ(C", type: gtc}]
