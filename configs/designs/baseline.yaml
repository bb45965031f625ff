# A first implementable design (Table 3 row "BS1pp, BS2pp, BS1ct"): pre-processing and census
# pipelined, census codes in DDR, best-match loops rolled. See configs/paper/01_*.yaml.
include: ../paper/01_bs1pp_bs2pp_bs1ct.yaml
plen_module:
  name: baseline (BS1pp, BS2pp, BS1ct pipelined)
