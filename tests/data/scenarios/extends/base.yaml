# A base with a sweep and values the children override.
name: base
plant:
  M: 10
  D: 25
controller:
  type: lqr
  alpha: 0.3
human:
  noise: {std: 0.5, seed: 7}
sweep:
  controller.alpha: [0.2, 0.4]
