# expect: 3:11 expected one of: side, top, front, ee, track, free
video:
  camera: drone
