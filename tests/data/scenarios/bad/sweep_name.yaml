# expect: 3:3 cannot be swept
sweep:
  name: [a, b]
