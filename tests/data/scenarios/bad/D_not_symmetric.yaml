# expect: 4:18 must be symmetric
plant:
  dof: 2
  D: [[1, 0.5], [0.2, 1]]
