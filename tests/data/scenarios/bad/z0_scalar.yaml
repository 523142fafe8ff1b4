# expect: 3:7 expected a list of 2 numbers
task:
  z0: 0
