# Latencies of the HLS operator library at reference_clock_mhz (200 MHz, the paper's PL clock), shared by every design.
# Sources: facts §2 (BRAM), §8 (HLS rules); the rest are calibrated (docs/calibration-method.md).
hls_operators:
  # The float cores' latencies below (float_divide, lens grid, pixel classification) are pipeline
  # stages at this clock. Their logic delay is fixed, so at another clock.pl_clock_mhz HLS gives
  # them ceil(cycles x pl_clock / reference) stages (32 for the divider at 400 MHz, 8 at 100 MHz);
  # the other entries are one compare or one quotient bit a cycle at any PL clock.
  reference_clock_mhz: 200            # H paper §6: the Plen-Module's clock, at which these were set
  # BRAM reads: bram.read_latency_cycles + bram.output_register of zcu102.yaml (2 cycles at 200 MHz).
  compare_cycles: 1                   # calibrated: one integer compare/select per cycle at 200 MHz (L)
  float_divide_cycles: 16             # calibrated: HLS fdiv core latency at 200 MHz (L; Vitis fdiv 10-30)
  fixed_divide_per_bit_cycles: 1      # calibrated: radix-2 divider, one quotient bit per cycle (L)
  lens_grid_iteration_cycles: 12      # calibrated: BS1pp, centre + type + index of one lens (L)
  pixel_classify_iteration_cycles: 6  # calibrated: BS2pp, distance to the centre and Eq. 12 test (L)
  loop_entry_exit_cycles: 2           # H facts §8: +1 entry and +1 exit cycle per non-flattened loop
  dsp48e2:
    # DSP48E2 slices per operator instance (Table 3's DSP column; model/hls/dsp.h has the sharing
    # rule). Not in the facts file: the Floating-Point Operator cores HLS instantiates (PG060).
    float_multiply: 3                 # calibrated: fmul, HLS's default max_dsp core (L, PG060; not fitted)
    float_add: 2                      # calibrated: fadd/fsub full_dsp core (L, PG060; not fitted)
    float_divide: 0                   # calibrated: fdiv is built from fabric (L, PG060; not fitted)
