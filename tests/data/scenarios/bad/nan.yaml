# expect: 3:6 plant.M must be a finite number
plant:
  M: .nan
