# The design closest to the paper's final one (Table 3 "Memory_Opt.", Table 5): the last step of
# the Table 3 sequence in configs/paper/. See that file for what each knob models.
include: ../paper/08_memory_opt.yaml
plen_module:
  name: final (Memory_Opt.)
