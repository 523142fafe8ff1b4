# Fixed CGT, alpha 0.2 (robot leading) throughout.
extends: mind_change_base.yaml
name: mind_change_cgt
