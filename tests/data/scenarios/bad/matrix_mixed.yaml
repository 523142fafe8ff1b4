# expect: 3:12 mixes numbers and rows
weights:
  Qhh: [1, [0, 1]]
