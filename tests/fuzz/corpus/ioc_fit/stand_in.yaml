# Stand-in fit file: the loader only checks that it exists; human_models parses it.
ioc:
  game: cgt
