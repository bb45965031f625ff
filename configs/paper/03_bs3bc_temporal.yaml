# Table 3 row 3 "BS3bc, Temporal" (Section 5.2 applied to BS3bc): the pipeline moves to the
# candidate loop of the epipolar search (Fig. 11); the target loop is rolled again, so its
# iterations no longer overlap (the paper's HLS latency rises from 1.34e9 to 1.85e9).
include: 02_bs2bc_temporal.yaml
plen_module:
  name: "BS3bc, Temporal"
  paper_section: "5.2 Temporal Parallelization applied to BS3bc"
  best_match:
    target_loop: {pipelined: false}
    candidate_loop: {pipelined: true}
