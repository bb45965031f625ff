# How the final design's target loop stops (docs/plen-module.md, docs/paper.md row 8): leaving the
# loop at the early-termination stop, or a fixed trip count whose later targets are disabled,
# against the match threshold that decides where the search stops. With the fixed trip count the
# time does not depend on the threshold; with the exit it grows with it.
name: early_termination
base: ../designs/final.yaml
axes:
  plen_module.best_match.early_termination: [exit, predicated]
  plen_module.algorithm.match_threshold_bits: [2, 4, 8]
metrics: [execution_time_ms, stages.best_match.iterations, depth.metrics.bad_pixel_rate_percent, depth.metrics.density]
