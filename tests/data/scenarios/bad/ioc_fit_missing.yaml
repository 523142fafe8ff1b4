# expect: 4:8 human.fit: no such file
human:
  model: ioc
  fit: no_such_fit.yaml
