# expect: 3:11 video.height must be an integer in [16, 8192]
video:
  height: 0
