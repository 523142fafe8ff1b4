# expect: 3:8 expected an integer
plant:
  dof: 1.5
