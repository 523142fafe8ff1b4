# expect: 3:8 video.fps must be > 0
video:
  fps: 0
