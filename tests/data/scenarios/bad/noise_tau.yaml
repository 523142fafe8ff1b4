# expect: 3:26 human.noise.tau must be > 0
human:
  noise: {kind: ou, tau: 0}
