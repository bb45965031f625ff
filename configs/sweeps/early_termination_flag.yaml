# When a pipelined target loop with the census codes in DDR may start the next target
# (docs/plen-module.md, "When the next target may start"; docs/paper.md rows 2 and 6): before the
# early-termination flag of the target before it is known (overlapped) or after it (strict, HLS's
# rule for a plain exit), against the targets an iteration and the distance at which the flag is
# consumed. Base: Table 3's Combination row.
name: early_termination_flag
base: ../paper/06_combination.yaml
axes:
  plen_module.best_match.early_termination_flag: [overlapped, strict]
  plen_module.best_match.target_loop.unroll_factor: [1, 2]
  plen_module.best_match.early_termination_distance: [1, 2]
metrics: [execution_time_ms, schedule.target_loop.ii, hls_estimate_cycles]
