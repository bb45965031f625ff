# Census window 3 / 5 / 7: speed against accuracy (docs/sweeps.md). The default scene carries its
# ground truth, so report.json has depth.metrics.bad_pixel_rate_percent.
name: census_window
base: ../designs/final.yaml
axes:
  plen_module.algorithm.census_window: [3, 5, 7]
metrics: [execution_time_ms, bram18k, depth.metrics.bad_pixel_rate_percent, depth.metrics.density]
