# Designs as an axis (docs/sweeps.md): the last three Table 3 rows, each with one m_axi burst or
# the HLS default of 16 in flight per port. Every point runs its own design file, with the other
# axes set on top.
name: designs
axes:
  base: [../paper/06_combination.yaml, ../paper/07_hamm_distance.yaml, ../paper/08_memory_opt.yaml]
  plen_module.memory.max_outstanding: [1, 16]
metrics: [execution_time_ms, bram18k, stages.best_match.stall_cycles]
