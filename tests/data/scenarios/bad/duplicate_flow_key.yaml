# expect: 2:18 duplicate key 'dt'
sim: {dt: 0.001, dt: 0.002}
