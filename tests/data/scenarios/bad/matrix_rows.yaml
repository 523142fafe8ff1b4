# expect: 3:8 has 1 rows (expected 2x2
weights:
  Qhh: [[1, 0]]
