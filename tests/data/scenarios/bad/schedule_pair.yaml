# expect: 3:21 expected a pair [t, alpha]
controller:
  alpha: [[0, 0.2], [5]]
