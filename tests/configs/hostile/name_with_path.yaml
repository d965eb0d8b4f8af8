# expect: name
name: ../../etc
