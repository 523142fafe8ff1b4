# expect: 3:6 plant.M must be positive definite
plant:
  M: 0
