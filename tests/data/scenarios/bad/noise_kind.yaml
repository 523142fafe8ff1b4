# expect: 3:17 expected one of: white, ou
human:
  noise: {kind: pink}
