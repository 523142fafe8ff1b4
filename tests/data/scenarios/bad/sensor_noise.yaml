# expect: 3:23 sim.sensor.noise_std must be >= 0
sim:
  sensor: {noise_std: -0.5}
