# expect: 3:10 needs human.fit
human:
  model: ioc
