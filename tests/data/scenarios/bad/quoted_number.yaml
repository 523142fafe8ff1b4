# expect: 3:10 write numbers unquoted
controller:
  alpha: "0.5"
