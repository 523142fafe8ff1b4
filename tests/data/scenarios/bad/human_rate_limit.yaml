# expect: 3:15 human.rate_limit must be > 0
human:
  rate_limit: -.inf
