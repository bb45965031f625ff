# Table 3 row 1 "BS1pp, BS2pp, BS1ct" (Section 6, first optimisation step): pre-processing (lens grid
# BS1pp, pixel classification BS2pp) and the census transform (BS1ct) pipelined. Everything else is
# the first implementable design: census codes in DDR, best-match loops rolled and not pipelined,
# sequential-chain Hamming distance, float32 depth, one HP port, row-major image.
include:
  - ../platform/zcu102.yaml
  - ../platform/hls_operators.yaml

plen_module:
  name: "BS1pp,BS2pp,BS1ct"
  paper_section: "Section 6 (Table 3 row 1); loops of Section 5.1 Table 1"
  scan_order: row_major
  preprocessing:
    lens_loop: {pipelined: true}
    pixel_loop: {pipelined: true}
  census:
    pixel_loop: {pipelined: true}
    line_buffer_partition: complete
  best_match:
    census_storage: ddr
    target_loop: {pipelined: false, unroll_factor: 1}
    candidate_loop: {pipelined: false, unroll_factor: 1}
    # Section 5.3 (Fig. 11): "matching is performed within its physical boundaries", M = 22 being
    # the most pixels an epipolar line holds there: the loop runs over the candidates inside the target.
    candidate_trip_count: target_span
    hamming: sequential_chain
    validity_lut_in_bram: false
    # Section 5.2: the search "stops and the next reference pixel is selected": a data-dependent
    # exit from the target loop (Memory_Opt. changes it to a fixed trip count; docs/paper.md row 8).
    early_termination: exit
  depth:
    pixel_loop: {pipelined: true}
  # The dataflow channel between the stages: a ping-pong of 2 slices (UG1399 config_dataflow default).
  channel_depth_slices: 2
  memory:
    image_hp_ports: [0]
    output_hp_port: 0
    image_layout: row_major
    # m_axi: 128-bit data (the HP port's width, facts §4), UG1399's default bursts of 16 beats and 16 reads outstanding
    data_width_bytes: 16
    max_burst_beats: 16
    max_outstanding: 16
  algorithm:
    census_neighbourhood: image   # Eqs. 13-14 over the raw image, as Section 5.4's line-buffer census computes it
    arithmetic: float32
    census_window: 5              # Section 6: "census window size was 5x5" (M x M - 1 = 24-bit codes, Section 5.4)
    match_threshold_bits: 4       # not in the paper: chosen for accuracy, not fitted (docs/paper.md, "The match threshold")
