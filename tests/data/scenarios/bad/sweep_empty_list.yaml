# expect: 3:21 an empty list
sweep:
  controller.alpha: []
