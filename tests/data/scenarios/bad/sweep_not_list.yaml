# expect: 3:21 expected a non-empty list
sweep:
  controller.alpha: 0.5
