# expect: 3:10 human.model: ioc needs fit
human:
  model: ioc
