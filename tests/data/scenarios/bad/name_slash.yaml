# expect: 2:7 not a safe folder name
name: a/b
