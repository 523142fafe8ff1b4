# expect: 3:44 alpha_max must be >= alpha_min
controller:
  arbitration: {alpha_min: 0.6, alpha_max: 0.4}
