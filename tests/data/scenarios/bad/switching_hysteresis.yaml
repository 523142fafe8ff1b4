# expect: 4:43 threshold +- hysteresis
controller:
  type: switching
  switching: {threshold: 0.5, hysteresis: 0.5}
