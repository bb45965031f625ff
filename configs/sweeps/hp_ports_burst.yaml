# Memory: which HP ports read the image x the longest burst x the outstanding reads per port
# (docs/sweeps.md). Timing-only: the 48 points share one functional result.
name: hp_ports_burst
base: ../designs/final.yaml
axes:
  plen_module.memory.image_hp_ports: [[0], [0, 3], [0, 1, 2, 3]]
  plen_module.memory.max_burst_beats: {from: 4, to: 16, step: 4}   # 4 8 12 16
  plen_module.memory.max_outstanding: [1, 2, 4, 8]
metrics: [execution_time_ms, execution_cycles, bram18k, ddr.bandwidth_gb_per_s, ddr.row_hit_rate]
