# Generated (do not edit): phrisim run scenarios/ur5/experiment_ioc_record.yaml -o R &&
#   phrisim ioc R/trajectory.csv --scenario scenarios/ur5/experiment_ioc_record.yaml -o this file
# phrisim ioc fit: u_h = -gain (z - setpoint); weights for the assumed game
ioc:
  game: cgt
  alpha: 0.5
  gain: [[44.954704012142756, 12.056599788490939]]
  setpoint: [0.45011111213784777, 0]
  weights:
    Qhh: [[1.009332445061162, 0], [0, 0]]
    Rh: [[0.0004994407208987754]]
  std_errors:  # delta method from the regression residual
    Qhh: [[0.004034803472276416, 0], [0, 0.0011446823221286106]]
    Rh: [[4.03554661476032e-06]]
  gain_residual: 0.3514526821723051
  weight_residual: 4.5162085737887966e-05
  samples: 10001
  normalised: false
  robot_gain: [[44.721359549995874, 12.069566449165471]]
  robot_gain_source: data
  condition: 3.365834182587867
  reproduced_gain_error: 0.0021579899204619813
