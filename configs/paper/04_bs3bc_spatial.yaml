# Table 3 row 4 "BS3bc, Spatial" (Section 5.3, Fig. 12): the candidate loop is unrolled, two
# candidates compared side by side per pipeline iteration.
include: 03_bs3bc_temporal.yaml
plen_module:
  name: "BS3bc, Spatial"
  paper_section: "5.3 Spatial Parallelization (Fig. 12) on BS3bc"
  best_match:
    candidate_loop: {unroll_factor: 2}
