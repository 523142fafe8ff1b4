# expect: 4:3 duplicate key 'M'
plant:
  M: 10
  M: 20
