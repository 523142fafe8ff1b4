ioc:
  game: cgt
  alpha: 0.5
  gain: [[44.7, 12.1]]
  setpoint: [0.75, 0]
  weights: {Qhh: [[1, 0], [0, 1e-4]], Rh: [[5e-4]]}
  std_errors: {Qhh: [[0.01, 0], [0, 1e-6]], Rh: [[1e-5]]}
  gain_residual: 0.01
  weight_residual: 1e-9
  samples: 1000
