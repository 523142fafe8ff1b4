# Both players learning each other (Li et al. 2019): the paper's Sim 1 plant, weights and
# targets under NCGT (alpha 0.5). Neither is told the other's law. The robot estimates the
# human's (controller.human_model, rls) and best-responds to it every 10 ms; the human
# estimates the robot's (human.belief.source: estimated, rls) and best-responds to it every
# 10 ms. Each starts from the LQR gain of its own weights as its guess of the partner's gain.
# Mutual best responses at the true gains are the Nash equilibrium, but in this set-point task
# they do not get there: each sees a partner whose gain changes every 10 ms, and the data stop
# exciting once the state is at rest (docs/estimation.md: the run ends at 3.58 m). Shipped as
# that failure case; with a robot that knows its law, the human's estimate converges (tests).
extends: ../paper/base.yaml
name: both_estimating
controller:
  type: ncgt
  human_model:
    source: estimated
    estimator: {kind: rls}
    update_period: 0.01
human:
  belief:
    source: estimated
    estimator: {kind: rls}
    update_period: 0.01
