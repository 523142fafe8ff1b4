# expect: 3:10 video.width must be even
video:
  width: 641
