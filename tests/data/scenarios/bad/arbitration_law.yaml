# expect: 3:22 unknown value 'voice' (expected one of: force)
controller:
  arbitration: {law: voice}
