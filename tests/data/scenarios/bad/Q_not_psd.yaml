# expect: 3:12 weights.Qhh must be positive semidefinite
weights:
  Qhh: [1, -1e-4]
