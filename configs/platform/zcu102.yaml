# ZCU102 (XCZU9EG-FFVB1156-2-E) platform parameters for plensim.
# Sources: /work/shared/reference/zcu102-facts.md (section numbers below). Confidence as there:
# H = vendor doc / board file, M = measurement / forum / derived. "# calibrated:" marks L values
# (engineering estimates) that must be calibrated before they are trusted.
# Units are in the key names (docs/configuration.md). Design files include this file and override.

clock:
  pl_clock_mhz: 200                   # H design: the Plen-Module runs at 200 MHz (facts scope, paper §6)
  pl0_default_clock_mhz: 100          # H preset.xml PL0 default (facts §3)

ps:
  apu_clock_mhz: 1200                 # H preset.xml (facts §3)
  fpd_switch_clock_mhz: 533.33        # H preset.xml TOPSW_MAIN (facts §3)
  lpd_switch_clock_mhz: 500           # H preset.xml (facts §3)

ddr4_controller:
  # DDR4-2133P, 64-bit, no ECC (facts §3, XilinxBoardStore zcu102/3.4 preset.xml); data rate = 2 x clock.
  clock_mhz: 1066.67                  # H preset.xml DDR_CTRL 1067 MHz, tCK 0.9375 ns
  bus_width_bits: 64                  # H preset.xml
  cl_cycles: 15                       # H preset.xml, DDR clock cycles (tCK)
  cwl_cycles: 14                      # H preset.xml
  trcd_cycles: 15                     # H preset.xml (14.06 ns)
  trp_cycles: 15                      # H preset.xml (14.06 ns)
  tras_ns: 33                         # H preset.xml tRAS(min)
  trc_ns: 47.06                       # H preset.xml
  tfaw_ns: 30                         # H preset.xml
  burst_length_beats: 8               # H DDR4 BL8 = 64 B on 64 bit (facts §10)
  bank_group_count: 4                 # H preset.xml (2 bank-group bits)
  banks_per_group_count: 4            # H preset.xml (2 bank bits) -> 16 banks
  row_address_bits: 15                # H preset.xml
  column_address_bits: 10             # H preset.xml
  page_size_bytes: 8192               # M derived: 1024 columns x 8 B (facts §10)
  efficiency_fraction: 0.75           # M Manev et al. FPT'19: ~75 % of peak on ZCU102 (facts §3)
  read_latency_idle_ns: 60            # calibrated: L estimate, controller + DRAM, idle (facts §10)
  reads_before_writes: true           # M SPA-UG ch.6: under congestion reads get priority (facts §3)

hp_port:
  # S_AXI_HP0..3_FPD through the AFI (facts §4, UG1085 "AXI Interface Programming").
  data_width_bits: 128                # H UG1085; Xilinx recommends 128 bit + BL16
  clock_mhz: 200                      # H design
  max_burst_ps_beats: 16              # H UG1085: AXI3 inside the PS, longer bursts are sliced
  max_burst_pl_beats: 256             # H AXI4 / XD099
  burst_boundary_bytes: 4096          # H AXI4: no burst crosses a 4 KB boundary
  read_command_queue_entries: 8       # H UG1085
  write_command_queue_entries: 8      # H UG1085
  max_outstanding_ids: 8              # H UG1085: 8 unique IDs per port per channel
  issuing_capability_txns: 16         # H UG1085: programmable up to 16
  read_fifo_bytes: 2048               # H UG1085: 128 x 128 bit
  write_fifo_bytes: 2048              # H UG1085: 128 x 128 bit
  early_bresp: false                  # H UG1085: BVALID comes from the DDR controller
  read_latency_first_beat_ns: 150     # calibrated: L estimate 100-250 ns, ARVALID -> first RVALID (facts §4)
  write_bresp_latency_ns: 150         # calibrated: L estimate, no early BRESP (facts §10)
  shared_xpi_ports: [1, 2]            # H UG1085 "PL-PS Interface Specifics": HP1 + HP2 share XPI4
  qos_best_effort: true               # H PG201 "DDR Traffic Class": AFIFM forces AxQOS to 0

axi_interconnect:
  register_slice: light               # H PG059: light = 1 stage plus a bubble; full = 2-deep FIFO
  cdc_per_direction_cycles: 2         # M Xilinx forum (expert reply): ~2 clocks per CDC per direction (facts §5)
  axilite_bridge_cycles: 4            # M Xilinx forum: AXI -> AXI-Lite bridge adds >= 4 clocks (facts §5)

axi_lite:
  # HLS s_axilite control port over M_AXI_HPM0_FPD (facts §5).
  data_width_bits: 32                 # H HLS s_axilite
  read_latency_cpu_ns: 300            # M Xilinx forum: 304 ns (R5 via HPM0_LPD @250 MHz)
  write_latency_cpu_ns: 310           # M Xilinx forum: 314 ns (posted; the CPU stalls much less)
  read_gap_cycles: 14                 # M Xilinx forum: 14 PL clocks dead time between CPU reads
  ctrl_offset_bytes: 0x00             # H UG1399 "Controlling Hardware": ap_start/done/idle/ready, auto_restart
  gie_offset_bytes: 0x04              # H UG1399
  ier_offset_bytes: 0x08              # H UG1399
  isr_offset_bytes: 0x0C              # H UG1399 (toggle on write)
  args_offset_bytes: 0x10             # H UG1399: first argument
  arg_stride_bytes: 8                 # H UG1399: data word + reserved word per argument

gic:
  # Arm GIC-400 (GICv2) in the APU (facts §6, UG1085 "Interrupt Registers").
  pl_irq_lines_count: 16              # H PG201: IRQ_F2P[15:0]
  pl_irq_gic_ids: [121, 122, 123, 124, 125, 126, 127, 128, 136, 137, 138, 139, 140, 141, 142, 143]  # H PG201
  irq_trigger: level                  # H UG1399: held until software toggles ISR[0]
  isr_entry_latency_baremetal_ns: 500     # calibrated: L estimate 300-1000 ns (facts §6)
  isr_entry_latency_linux_user_ns: 20000  # calibrated: L estimate 10-50 us, UIO wake-up (facts §6)

axi_timer:
  counter_width_bits: 32              # H PG079: 32-bit dual timer (cascadable to 64)
  clock_mhz: 200                      # M PG079: counter clock = s_axi_aclk -> 5 ns per tick (facts §7)

bram:
  # UltraScale+ block RAM (facts §1, §2).
  ramb36_count: 912                   # H HLS report: 912 RAMB36 = 1824 RAMB18 (facts §0)
  ramb36_capacity_bits: 36864         # H 36 Kib per RAMB36 (splittable into 2 x 18 Kib)
  port_count: 2                       # H UG573 / UG1393: true dual port, 1 access per port per cycle
  read_latency_cycles: 1              # H UG573 "Read Operation": 1, +1 with the output register
  output_register: false              # H UG573 "Optional Output Registers" (design choice)
  max_width_tdp_bits: 36              # H conversion methodology: 1Kx36 TDP (RAMB36)
  max_width_sdp_bits: 72              # H conversion methodology: 512x72 SDP (RAMB36)
  energy_per_access_pj: 15            # calibrated: L, DS512 Virtex-5 figures scaled to 16 nm (facts §9)

power:
  paper_total_w: 7.1                  # paper Table 5: measured total, the value to compare against
  ps_w: 3.0                           # calibrated: L estimate 2.5-3.5 W, APU + DDR controller/PHY (facts §9)
  device_static_w: 0.75               # calibrated: L estimate 0.6-0.9 W (facts §9)
  ddr_energy_pj_per_bit: 15           # M/L Horowitz ISSCC'14 + Ramulator IDDs incl. I/O (facts §9)

hls:
  # Vitis HLS tool defaults the schedule assumes (facts §8) and adder-timing calibration (model/hls/adder.h).
  maxi_latency_cycles: 64             # H UG1399 "Options for Controlling AXI4 Burst Behavior"
  maxi_max_read_burst_beats: 16       # H UG1399 max_read_burst_length default
  maxi_max_write_burst_beats: 16      # H UG1399 max_write_burst_length default
  maxi_read_outstanding_txns: 16      # H UG1399 num_read_outstanding default
  maxi_write_outstanding_txns: 16     # H UG1399 num_write_outstanding default
  fifo_depth_default_entries: 2       # H UG1399 config_dataflow -fifo_depth
  pipo_buffers_default_count: 2       # H UG1399 config_dataflow default channel pingpong
  clock_uncertainty_fraction: 0.125   # M HLS default 12.5 % of the period
  adder_level_delay_ns: 0.6           # calibrated: L, one level of the Hamming adder tree (LUT + CARRY8 + route)
  chain_delay_per_bit_ns: 0.6         # calibrated: L, one step of a sequential popcount chain
