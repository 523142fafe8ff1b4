# expect: 3:3 expected one of: dof, M, D, K
plant:
  mass: 10
