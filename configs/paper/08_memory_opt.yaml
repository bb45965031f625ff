# Table 3 row 8 "Memory_Opt." (Section 5.5, Figs. 15-16): the image partitioned into column blocks
# stored contiguously and read through several HP ports in parallel, the validity lookup table and
# the census codes in BRAM, the circular shift buffer of R x C0 (C0 = 92 columns plus the current
# one, rounded to the bank factor) sliding along columns, partitioned so that the unrolled
# candidates read in parallel. This is the final design of Table 5.
include: 07_hamm_distance.yaml
plen_module:
  name: "Memory_Opt."
  paper_section: "5.5 Memory Optimizations (Figs. 15, 16); Table 5 final design"
  scan_order: column_major
  best_match:
    census_storage: bram
    validity_lut_in_bram: true
    # The target loop keeps the plan's fixed 18 iterations; the early-termination flag only disables
    # the matching after a stop. Not named in Section 5.5; the paper's own figures imply it: its
    # measured 27.18 ms is 81 % of its HLS maximum latency, as much as a search of every target by
    # every valid pixel gives (docs/paper.md, row 8).
    early_termination: predicated
    buffer_slices: 92                # C0 = 92 (Section 5.5: 4 micro-images of 23 px)
    buffer_partition: cyclic         # [column][row] banks: 23 columns x 32 rows, so that the M = 22
    buffer_partition_slices_factor: 23      # unrolled candidates of every target read in one cycle
    buffer_partition_positions_factor: 32
  memory:
    image_hp_ports: [0, 3]
    image_layout: column_blocks
    block_columns: 32
