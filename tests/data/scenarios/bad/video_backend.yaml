# expect: 3:12 expected one of: osmesa, egl
video:
  backend: vulkan
