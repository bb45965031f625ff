# Census shift buffer: C0 (buffer_slices) x cyclic partition factor (docs/sweeps.md). The factor
# must divide C0: 96 / 16 works, 100 / 8 does not, and such a point fails with the model's error
# (shown in the table) while the sweep goes on.
name: buffer_partition
base: ../designs/final.yaml
axes:
  plen_module.best_match.buffer_slices: [96, 100, 128]
  plen_module.best_match.buffer_partition_slices_factor: [2, 4, 8, 16]
constraints:
  - bram18k <= 1824
metrics: [execution_time_ms, bram18k, census_buffer_port_utilisation]
