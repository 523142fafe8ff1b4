# expect: 3:9 expected one of: x, y, z
sim:
  axis: w
