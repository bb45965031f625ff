# DDR4 speed grade (docs/sweeps.md): clock period, the CAS/RCD/RP latencies and the spacing rules
# move together, so the axes are zipped. JEDEC bins: DDR4-1600K (11-11-11), 1866M (13-13-13), 2133P (15-15-15,
# the ZCU102 preset), 2400R (16-16-16).
name: ddr_speed
base: ../designs/final.yaml
mode: zip
axes:
  ddr4_controller.tck_ns:      [1.25, 1.071, 0.9375, 0.833]
  ddr4_controller.cl_cycles:   [11, 13, 15, 16]
  ddr4_controller.cwl_cycles:  [9, 10, 14, 12]
  ddr4_controller.trcd_cycles: [11, 13, 15, 16]
  ddr4_controller.trp_cycles:  [11, 13, 15, 16]
  # JESD79-4 spacing rules of the same bins (x8 devices), in tCK (docs/calibration-method.md)
  ddr4_controller.tccd_l_cycles: [5, 5, 6, 6]
  ddr4_controller.trrd_l_cycles: [5, 5, 6, 6]
  ddr4_controller.twtr_s_cycles: [2, 3, 3, 3]
  ddr4_controller.twtr_l_cycles: [6, 7, 8, 9]
  ddr4_controller.trtp_cycles:   [6, 7, 8, 9]
metrics: [execution_time_ms, bram18k, ddr.bandwidth_gb_per_s, ddr.row_hit_rate]
