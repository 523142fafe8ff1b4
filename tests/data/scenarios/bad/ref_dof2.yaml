# expect: 4:10 expected 4
plant: {dof: 2}
task:
  ref_h: [1, 0]
