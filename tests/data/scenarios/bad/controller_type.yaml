# expect: 3:9 expected one of: cgt, lqr, ncgt, switching
controller:
  type: pid
