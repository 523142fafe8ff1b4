# Anchors and aliases are plain YAML: allowed within the alias limit.
name: anchors
weights:
  Qhh: &q [1, 1e-4]
  Qrr: *q
