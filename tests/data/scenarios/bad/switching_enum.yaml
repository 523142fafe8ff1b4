# expect: 3:28 expected one of: cgt, lqr, ncgt
controller:
  switching: {robot_leads: pid}
