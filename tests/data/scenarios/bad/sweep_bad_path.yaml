# expect: 3:3 not a dotted key path
sweep:
  controller..alpha: [0.1]
