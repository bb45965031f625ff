# Table 3 row 6 "Combination" (Section 6): temporal and spatial parallelism together on BS2bc and
# BS3bc: the target loop pipelined, the candidate loop fully unrolled inside it (every candidate
# its own comparator), targets one per iteration. The target iterations overlap: the next target
# starts before the flag of the one before it is known (early_termination_flag: overlapped, the
# loop-carried dependence of row 2 declared away), which is the reading under which the model
# reaches the paper's 334 ms; with row 2's strict flag the same loop takes 741 ms (docs/paper.md, row 6).
include: 05_bs2bc_spatial.yaml
plen_module:
  name: "Combination"
  paper_section: "Section 6: combination of temporal and spatial parallelization on BS2bc and BS3bc"
  best_match:
    target_loop: {pipelined: true, unroll_factor: 1}
    candidate_loop: {pipelined: false, unroll_factor: 1}
    early_termination_flag: overlapped
    # A choice the paper leaves open (docs/paper.md, row 6): the loop leaves at the stopping
    # target's flag, the targets started after it flushed, as a pixel x target loop flattened by
    # hand. HLS's rule for a pipelined loop nested in the pixel loop lets them drain (`drained`):
    # 411 ms here, +23 %.
    in_flight_targets_at_stop: flushed
