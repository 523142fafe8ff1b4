# expect: 3:8 weights.Rhr must be positive semidefinite
weights:
  Rhr: -1
