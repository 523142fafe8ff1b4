# expect: 3:10 controller.arbitration
controller:
  alpha: {law: force}
