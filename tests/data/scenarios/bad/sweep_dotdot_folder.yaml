# expect: 3:15 cannot be part of a folder name
sweep:
  human.fit: [".."]
