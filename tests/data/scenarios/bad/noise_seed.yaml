# expect: 3:17 human.noise.seed: expected an integer
human:
  noise: {seed: -3}
