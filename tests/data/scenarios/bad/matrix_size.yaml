# expect: 4:6 diagonal list of 3 entries (expected 2x2
plant:
  dof: 2
  M: [1, 2, 3]
