name: arbitration
controller:
  type: switching
  alpha: 0.3
  arbitration: {law: force, gain: 0.05, alpha_min: 0.1, alpha_max: 0.9, rate_limit: .inf}
