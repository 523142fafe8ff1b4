# expect: 3:8 plant.dof must be an integer in [1, 6]
plant:
  dof: 0
