# A first implementable design (Table 3, row "BS1pp, BS2pp, BS1ct"): pre-processing and census
# pipelined, the census codes in DDR, the best-match loops not pipelined (every candidate an
# m_axi read), one HP port, row-major image.
include:
  - ../platform/zcu102.yaml
  - ../platform/hls_operators.yaml

plen_module:
  name: baseline (BS1pp, BS2pp, BS1ct pipelined)
  paper_section: "5.2 first paragraph; Table 3 row BS1pp,BS2pp,BS1ct"
  scan_order: row_major
  census:
    pixel_loop: {pipelined: true}
    line_buffer_partition: complete
  best_match:
    census_storage: ddr
    target_loop: {pipelined: false}
    candidate_loop: {pipelined: false}
    hamming: sequential_chain
    validity_lut_in_bram: false
  memory:
    image_hp_ports: [0]
    output_hp_port: 0
    image_layout: row_major
  algorithm:
    arithmetic: float32
