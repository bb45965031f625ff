# Table 3 row 5 "BS2bc, Spatial" (Section 5.3 on BS2bc): two target micro-images searched side by
# side (the paper's BRAM count halves to 5 and its HLS latency drops to 2.08e8).
include: 04_bs3bc_spatial.yaml
plen_module:
  name: "BS2bc, Spatial"
  paper_section: "5.3 Spatial Parallelization on BS2bc"
  best_match:
    target_loop: {unroll_factor: 2}
    # The two targets' candidate loops run as one loop. HLS merges loops of variable bounds only
    # when their trip counts are equal, and loops of constant bounds at the largest (UG1399
    # loop_merge); two targets' spans differ, so the merged loop has the constant bound M and runs
    # every candidate slot of both targets (docs/paper.md, row 5: the span of the longer target,
    # the hand-written alternative, is measured there).
    candidate_trip_count: fixed
