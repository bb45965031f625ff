# Table 3 row 2 "BS2bc, Temporal" (Section 5.2, Fig. 10): the target-selection loop is pipelined,
# N + ii (n_T - 1). HLS fully unrolls the loops inside a pipelined loop, so one iteration reads all
# M candidate codes; with the codes in DDR they queue on the single m_axi port. Section 5.2: the
# early-termination condition "results in inter-iteration (loop-carried) dependency that
# consequently increases ii": as HLS schedules a plain data-dependent exit, the next target starts
# only once this one's flag is known (early_termination_flag: strict, docs/plen-module.md), so the
# ii is the whole iteration (89 cycles) instead of the port's 22.
include: 01_bs1pp_bs2pp_bs1ct.yaml
plen_module:
  name: "BS2bc, Temporal"
  paper_section: "5.2 Temporal Parallelization (Fig. 10)"
  best_match:
    target_loop: {pipelined: true}
    early_termination_flag: strict
