# expect: 3:15 human.saturation must be > 0
human:
  saturation: 0
