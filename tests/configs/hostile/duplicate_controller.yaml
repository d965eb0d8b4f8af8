# expect: controller name A is used twice
controllers:
  - {name: A, type: gtc}
  - {name: A, type: mod}
