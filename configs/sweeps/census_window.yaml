# Census window 3 / 5 / 7, over the raw image or restricted to the centre's micro-image: speed
# against accuracy (docs/sweeps.md, docs/algorithm.md). The default scene carries its ground truth,
# so report.json has depth.metrics.bad_pixel_rate_percent.
name: census_window
base: ../designs/final.yaml
set:
  # A 7 x 7 window's 56-bit words do not fit the paper's 23 x 32 banks in the device (2961
  # BRAM_18K): each point banks its census buffer for itself (docs/plen-module.md, auto factors).
  plen_module.best_match.buffer_partition_slices_factor: auto
  plen_module.best_match.buffer_partition_positions_factor: auto
axes:
  plen_module.algorithm.census_window: [3, 5, 7]
  plen_module.algorithm.census_neighbourhood: [image, micro_image]
metrics: [execution_time_ms, bram18k, depth.metrics.bad_pixel_rate_percent, depth.metrics.density]
