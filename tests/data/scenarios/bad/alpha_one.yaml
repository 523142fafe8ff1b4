# expect: 3:10 controller.alpha must be in (0, 1)
controller:
  alpha: 1
