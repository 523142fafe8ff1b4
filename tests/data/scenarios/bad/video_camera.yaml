# expect: 3:11 expected one of: side, top, front, track
video:
  camera: drone
