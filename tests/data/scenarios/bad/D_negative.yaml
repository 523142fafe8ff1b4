# expect: 3:6 plant.D must be positive semidefinite
plant:
  D: -1
