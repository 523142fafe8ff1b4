# expect: 3:26 unknown value 'pid'
sweep:
  controller.type: [cgt, pid]
