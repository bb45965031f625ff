# Table 3 row 5 "BS2bc, Spatial" (Section 5.3 on BS2bc): two target micro-images searched side by
# side (the paper's BRAM count halves to 5 and its HLS latency drops to 2.08e8).
include: 04_bs3bc_spatial.yaml
plen_module:
  name: "BS2bc, Spatial"
  paper_section: "5.3 Spatial Parallelization on BS2bc"
  best_match:
    target_loop: {unroll_factor: 2}
