# Table 3 row 7 "Hamm_Distance" (Section 5.4, Fig. 14): the balanced adder tree for the Hamming
# distance and arbitrary-length fixed-point depth arithmetic.
include: 06_combination.yaml
plen_module:
  name: "Hamm_Distance"
  paper_section: "5.4 Census Transform: balanced-tree Hamming distance (Fig. 14), fixed point"
  best_match:
    hamming: balanced_tree
  algorithm:
    arithmetic: fixed_point
    fixed_integer_bits: 8
    fixed_fraction_bits: 8
