# expect: 3:32 duplicate value '0.2'
sweep:
  controller.alpha: [0.2, 0.5, 0.2]
