# expect: 3:7 weights.Rr must be positive definite
weights:
  Rr: 0
