# expect: 3:8 weights.Qrr must be symmetric positive semidefinite
weights:
  Qrr: [[1, 2], [2, 1]]
