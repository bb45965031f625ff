# Table 3 row 2 "BS2bc, Temporal" (Section 5.2, Fig. 10): the target-selection loop is pipelined,
# N + ii (n_T - 1). HLS fully unrolls the loops inside a pipelined loop, so one iteration reads all
# M candidate codes; with the codes in DDR they queue on the single m_axi port.
include: 01_bs1pp_bs2pp_bs1ct.yaml
plen_module:
  name: "BS2bc, Temporal"
  paper_section: "5.2 Temporal Parallelization (Fig. 10)"
  best_match:
    target_loop: {pipelined: true}
