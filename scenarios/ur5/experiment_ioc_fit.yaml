# Generated (do not edit): phrisim run scenarios/ur5/experiment_ioc_record.yaml -o R &&
#   phrisim ioc R/trajectory.csv --scenario scenarios/ur5/experiment_ioc_record.yaml -o this file
# phrisim ioc fit: u_h = -gain (z - setpoint); weights for the assumed game
ioc:
  game: cgt
  alpha: 0.5
  gain: [[44.97907552635836, 12.075557476421974]]
  setpoint: [0.45011669502466195, 0]
  weights:
    Qhh: [[1.008661356841902, 0], [0, 0]]
    Rh: [[0.0004985679224561937]]
  std_errors:  # delta method from the regression residual
    Qhh: [[0.0040323795675701185, 0], [0, 0.0011393023793008301]]
    Rh: [[4.004607710760548e-06]]
  gain_residual: 0.35123969345906486
  weight_residual: 2.0598816296004033e-05
  samples: 10001
  normalised: false
  robot_gain: [[44.72135954999587, 12.069566449165539]]
  robot_gain_source: data
  condition: 3.3510274222304766
  reproduced_gain_error: 0.0015811197321889934
