# expect: 3:16 human.noise.std must be >= 0
human:
  noise: {std: -1}
