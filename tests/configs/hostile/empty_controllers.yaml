# expect: controllers
controllers: []
