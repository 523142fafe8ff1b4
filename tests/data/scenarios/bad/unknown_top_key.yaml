# expect: 3:1 unknown key 'plnat' at the top level
name: a
plnat: {M: 1}
