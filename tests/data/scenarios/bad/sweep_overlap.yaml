# expect: 4:3 overlap
sweep:
  human.noise: [{std: 1}]
  human.noise.std: [1, 2]
