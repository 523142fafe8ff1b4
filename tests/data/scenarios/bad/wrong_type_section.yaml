# expect: 2:8 plant: expected a map
plant: 5
