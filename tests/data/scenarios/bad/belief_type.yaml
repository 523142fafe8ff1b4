# expect: 3:18 expected one of: cgt, lqr, ncgt
human:
  belief: {type: switching}
