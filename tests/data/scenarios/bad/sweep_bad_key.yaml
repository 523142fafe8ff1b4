# expect: 3:3 'alhpa' is not a key of controller
sweep:
  controller.alhpa: [0.1]
