# expect: 3:11 expected one of: linear, mujoco
sim:
  engine: bullet
