# A human who changes its mind (scenarios/beyond/mind_change_base.yaml: CGT alpha 0.2, the
# human's target 0.3 m, then 0.6 m from t = 3 s) and a robot that is not told: it estimates the
# human's law online with the `observer` estimator and re-solves its game every 10 ms. The
# observer's update is least squares on its prediction error (the default, written out; Li's
# gradient, `update: gradient`, does not re-converge here: docs/estimation.md).
extends: ../beyond/mind_change_base.yaml
name: mind_change_observer
controller:
  human_model:
    source: estimated
    estimator: {kind: observer, update: least_squares}
    update_period: 0.01
