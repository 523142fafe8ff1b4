# The paper's Simulation 1 (CGT, alpha 0.5) with a robot that does not know the human: it
# believes the human aims where it does (prior ref_h = ref_r = 0.5 m) and estimates the
# human's law online (recursive least squares), re-solving its game every 10 ms.
extends: ../paper/base.yaml
name: sim1_wrong_prior
controller:
  human_model:
    source: estimated
    estimator: {kind: rls}
    update_period: 0.01
