# expect: 3:12 unknown key 'gain' in sim.sensor
sim:
  sensor: {gain: 2}
