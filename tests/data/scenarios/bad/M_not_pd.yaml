# expect: 4:6 positive definite
plant:
  dof: 2
  M: [[1, 2], [2, 1]]
