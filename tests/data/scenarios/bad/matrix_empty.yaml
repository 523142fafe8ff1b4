# expect: 3:8 an empty list
weights:
  Qhh: []
