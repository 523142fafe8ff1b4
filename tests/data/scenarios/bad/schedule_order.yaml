# expect: 3:32 increase strictly
controller:
  alpha: [[0, 0.2], [5, 0.5], [5, 0.8]]
