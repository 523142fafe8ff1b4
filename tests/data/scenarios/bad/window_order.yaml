# expect: 3:16 increase strictly
metrics:
  windows: [5, 3.5]
