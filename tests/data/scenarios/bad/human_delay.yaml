# expect: 3:10 human.delay must be >= 0
human:
  delay: -0.1
