# expect: 3:7 weights.Rh must be positive definite
weights:
  Rh: -5e-05
