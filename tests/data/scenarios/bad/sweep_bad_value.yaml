# expect: 3:27 controller.alpha must be in (0, 1)
sweep:
  controller.alpha: [0.1, 1.5]
