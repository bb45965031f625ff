# The paper's final design (Table 3, row "Memory_Opt."; Section 5.5): the image read through
# several HP ports from a contiguous block layout (Fig. 15b), census codes kept in a BRAM circular
# shift buffer of R x C0 with C0 = 92 (Fig. 16) whose partitioning gives every unrolled candidate
# its own port, the validity lookup table in BRAM, the target loop pipelined (temporal, BS2bc)
# with the candidate loop fully unrolled (spatial, BS3bc), the adder-tree Hamming distance and
# fixed-point depth arithmetic (row "Hamm_Distance").
include:
  - ../platform/zcu102.yaml
  - ../platform/hls_operators.yaml

plen_module:
  name: final (Memory_Opt.)
  paper_section: "5.5 Memory Optimizations; Table 3 row Memory_Opt."
  scan_order: column_major            # Fig. 16: the buffer slides along columns
  channel_depth_slices: 2
  preprocessing:
    lens_loop: {pipelined: true}
    pixel_loop: {pipelined: true}
  census:
    pixel_loop: {pipelined: true}
    line_buffer_partition: complete
  best_match:
    census_storage: bram
    target_loop: {pipelined: true}    # BS2bc temporal; fully unrolls the candidate loop (BS3bc spatial)
    candidate_loop: {pipelined: false}
    hamming: balanced_tree            # Section 5.4, Fig. 14
    buffer_slices: 96                 # C0 >= 92 columns ahead of the reference column plus itself, a multiple of the factor
    buffer_partition: cyclic
    buffer_partition_slices_factor: 8
    buffer_partition_positions_factor: 8
    validity_lut_in_bram: true
  depth:
    pixel_loop: {pipelined: true}
  memory:
    image_hp_ports: [0, 3]            # facts §3: HP0 and HP3 sit on separate DDR ports
    output_hp_port: 0
    image_layout: column_blocks
    block_columns: 32
    data_width_bytes: 16
    max_burst_beats: 16
  algorithm:
    census_window: 5
    l_max: 4
    arithmetic: fixed_point
    fixed_integer_bits: 8
    fixed_fraction_bits: 8
