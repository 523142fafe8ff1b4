# expect: 3:17 row 2 has 1 entries
weights:
  Qhh: [[1, 0], [0]]
