# Table 3 row 6 "Combination" (Section 6): temporal and spatial parallelism together on BS2bc and
# BS3bc: the target loop pipelined, the candidate loop fully unrolled inside it (every candidate
# its own comparator), targets one per iteration.
include: 05_bs2bc_spatial.yaml
plen_module:
  name: "Combination"
  paper_section: "Section 6: combination of temporal and spatial parallelization on BS2bc and BS3bc"
  best_match:
    target_loop: {pipelined: true, unroll_factor: 1}
    candidate_loop: {pipelined: false, unroll_factor: 1}
