# The design closest to the paper's final one (Table 3 "Memory_Opt.", Table 5): the last step of
# the Table 3 sequence in configs/paper/. See that file for what each knob models.
include: ../paper/08_memory_opt.yaml
plen_module:
  name: final (Memory_Opt.)
  # Section 5.5's column scan (Fig. 16) when the buffers fit the device (the R5-like frame: yes), else
  # the row scan: a tall frame's columns make C0 slices too large for the BRAM (plen-module.md).
  scan_order: auto
  best_match:
    # C0 = the reach of this camera's targets and a slice to fill, in 23-slice banks: 92 for the R5
    # (the paper's value, paper/08_memory_opt.yaml), more for larger micro-images (plen-module.md).
    buffer_slices: auto
    # The validity LUT in BRAM when the buffers then fit the device (the R5-like 512 x 512 frame:
    # yes, as in the paper), else in DDR (large frames of real cameras).
    validity_lut_in_bram: auto
    # The paper's 23 x 32 banks (paper/08_memory_opt.yaml) when they fit the device, else the
    # banking `auto` chooses (a large camera's long slices, e.g. a Raytrix R42's 7716 x 5364 frame).
    buffer_partition_fallback_auto: true
