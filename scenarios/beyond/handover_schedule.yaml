# A planned hand-over of the lead: alpha held at 0.2 for 2 s, then ramped to 0.9 over 2 s;
# CGT and the switching controller (NCGT -> CGT at alpha >= 0.55) side by side.
name: handover_schedule
description: "scheduled alpha 0.2 -> 0.9 between t = 2 s and 4 s"
plant: {dof: 1, M: 10, D: 25, K: 0}
task: {z0: [0, 0], ref_h: [0.6, 0], ref_r: [0.3, 0]}
weights: {Qhh: [1, 1e-4], Qhr: [0, 0], Qrh: [0, 0], Qrr: [1, 1e-4], Rh: 5e-4, Rr: 5e-4}
controller:
  type: cgt
  alpha: [[0, 0.2], [2, 0.2], [4, 0.9]]
  switching: {human_leads: cgt, robot_leads: ncgt, threshold: 0.5, hysteresis: 0.05, blend: 0.1}
human: {model: ideal}
sim: {engine: linear, duration: 8, dt: 0.001}
metrics: {windows: [8]}
sweep:
  controller.type: [cgt, switching]
