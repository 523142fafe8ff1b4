# expect: 4:16 not a schedule
controller:
  alpha: [[0, 0.2]]
  arbitration: {gain: 0.1}
