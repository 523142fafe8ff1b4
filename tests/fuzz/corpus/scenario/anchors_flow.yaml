name: fuzz_seed_anchors
weights: &w {Qhh: [[1, 0], [0, 1e-4]], Qrr: [1, 1e-4], Rh: 5e-4, Rr: 5e-4}
controller: {type: switching, alpha: [[0, 0.2], [5, 0.9]],
  switching: {human_leads: cgt, robot_leads: ncgt, threshold: 0.5, hysteresis: 0.05}}
video: {enabled: false, width: 640, height: 480, fps: 30, camera: side}
