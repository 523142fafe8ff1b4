# The force law drives alpha; NCGT while the robot leads, CGT once the human does (threshold
# 0.5 +- 0.05), the robot's effort blended over 0.1 s at each switch.
extends: mind_change_base.yaml
name: mind_change_switching
controller:
  type: switching
  arbitration: {law: force, gain: 0.1, alpha_min: 0.05, alpha_max: 0.95, rate_limit: 0.5}
  switching: {human_leads: cgt, robot_leads: ncgt, threshold: 0.5, hysteresis: 0.05, blend: 0.1}
