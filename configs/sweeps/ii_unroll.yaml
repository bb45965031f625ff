# Best-match stage: candidate-loop II x candidate-loop unroll (docs/sweeps.md). The target loop is
# not pipelined here (so it leaves at the early-termination stop: `early_termination: exit`), and
# the candidate loop inside it is pipelined at the target II and unrolled by the factor instead of
# fully. (With the target loop not pipelined its own target II would be read and have no effect.)
name: ii_unroll
base: ../designs/final.yaml
set:
  plen_module.best_match.target_loop.pipelined: false
  plen_module.best_match.early_termination: exit   # a rolled loop leaves at the stop (a predicated one needs a pipelined loop)
  plen_module.best_match.candidate_loop.pipelined: true
axes:
  plen_module.best_match.candidate_loop.target_ii: [1, 2, 4]
  plen_module.best_match.candidate_loop.unroll_factor: {from: 1, to: 8, points: 4, log: true}   # 1 2 4 8
constraints:
  - bram18k <= 1824
metrics: [execution_time_ms, execution_cycles, fps, bram18k, stages.best_match.achieved_ii]
