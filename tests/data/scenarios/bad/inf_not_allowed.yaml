# expect: 3:13 must be a finite number
sim:
  duration: .inf
