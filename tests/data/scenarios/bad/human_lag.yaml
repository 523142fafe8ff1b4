# expect: 3:8 must be a finite number
human:
  lag: .inf
