# expect: 3:10 expected one of: ideal, ioc
human:
  model: robot
