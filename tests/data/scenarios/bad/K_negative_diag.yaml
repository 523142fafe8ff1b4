# expect: 4:10 plant.K must be positive semidefinite
plant:
  dof: 2
  K: [1, -2]
