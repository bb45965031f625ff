# The candidate loop's trip count (docs/plen-module.md, "A candidate loop runs over the target's
# span"; docs/paper.md rows 3-5): the candidates inside the target only (target_span, Section 5.3)
# or all M of every target (fixed), on the three Table 3 rows whose candidate loop is pipelined.
name: candidate_trip_count
axes:
  base: [../paper/03_bs3bc_temporal.yaml, ../paper/04_bs3bc_spatial.yaml, ../paper/05_bs2bc_spatial.yaml]
  plen_module.best_match.candidate_trip_count: [target_span, fixed]
metrics: [execution_time_ms, hls_estimate_cycles, stages.best_match.stall_cycles]
