# Base paths are relative to the file that names them.
extends: ../child.yaml
name: deep
human:
  model: ioc
  fit: ../../fits/fit.yaml
