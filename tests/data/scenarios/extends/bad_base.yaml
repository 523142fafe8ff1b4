# The bad value lives here; the error must point at this file.
plant:
  D: -3
weights:
  Rr: 5e-4
