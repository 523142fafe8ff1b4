# expect: 3:12 expected true or false
video:
  enabled: yes
