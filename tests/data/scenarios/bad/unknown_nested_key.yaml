# expect: 3:11 unknown key 'sd' in human.noise
human:
  noise: {sd: 1}
