# expect: 4:1 duplicate key 'name'
name: a
sim: {dt: 0.001}
name: b
