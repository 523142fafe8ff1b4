# Fixed NCGT, alpha 0.2 throughout.
extends: mind_change_base.yaml
name: mind_change_ncgt
controller: {type: ncgt}
