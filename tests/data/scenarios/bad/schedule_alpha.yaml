# expect: 3:25 must be in (0, 1)
controller:
  alpha: [[0, 0.2], [5, 1.5]]
