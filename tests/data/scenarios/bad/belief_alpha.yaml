# expect: 3:19 human.belief.alpha must be in (0, 1)
human:
  belief: {alpha: 1.2}
