# ZCU102 (XCZU9EG-FFVB1156-2-E) platform parameters for plensim.
# Sources: /work/shared/reference/zcu102-facts.md (section numbers below). Confidence as there:
# H = vendor doc / board file, M = measurement / forum / derived. "# calibrated:" marks L values
# (engineering estimates) that must be calibrated before they are trusted.
# Units are in the key names (docs/configuration.md). Design files include this file and override.
# Sections are named like the model's modules; model/platform/platform_config.h reads them into
# the modules' *_params structs (one key per field, validated). Every key here is read by the
# model, so check_all_used() flags a misspelled override. Values the model does not take as a
# parameter (calibration targets, spec constants, derived values) are comments.

clock:
  pl_clock_mhz: 200                   # H design: the Plen-Module runs at 200 MHz (facts scope, paper §6)
  pl_clock_max_mhz: 775               # H DS925 "Clock Buffers Switching Characteristics": BUFG FMAX, -2 at VCCINT 0.85 V (XCZU9EG-2)
  # The PL-side AXI clocks (hp_port, axi_interconnect HPM0 PL side, axi_timer, axi_bram_controller)
  # are this clock unless the module's section sets its own clock_mhz; the Plen-Module's BRAM
  # buffers always run at it. Every one is at most pl_clock_max_mhz.
  # Vivado's PL0 default is 100 MHz (H preset.xml, facts §3); the design sets 200 MHz.

# PS clocks (facts §3), not parameters: the APU driver's costs are the measured AXI-Lite and
# interrupt latencies (axi_interconnect.hpm0_*, gic.*), and the XPI clock is axi_interconnect's.
#   APU 1200 MHz (H preset.xml); FPD switch TOPSW_MAIN 533.33 MHz (H); LPD switch 500 MHz (H).

ddr4_controller:
  # DDR4-2133P, 64-bit, no ECC (facts §3, XilinxBoardStore zcu102/3.4 preset.xml); data rate = 2 x clock.
  # Derived, not parameters: page = 2^column_bits x bus_width_bytes = 8 KiB (M, facts §10);
  # peak 2133.3 MT/s x 8 B = 17.07 GB/s (H derived, facts §3).
  # Calibration target, not a parameter: sustained efficiency ~0.75 of peak (M Manev et al. FPT'19, facts §3).
  tck_ns: 0.9375                      # H preset.xml: DDR_CTRL 1066.67 MHz, tCK 0.9375 ns
  bus_width_bytes: 8                  # H preset.xml: 64 bit
  burst_length_beats: 8               # H DDR4 BL8 = 64 B on 64 bit (facts §10)
  cl_cycles: 15                       # H preset.xml, DDR clock cycles (tCK)
  cwl_cycles: 14                      # H preset.xml
  trcd_cycles: 15                     # H preset.xml (14.06 ns)
  trp_cycles: 15                      # H preset.xml (14.06 ns)
  tras_ns: 33                         # H preset.xml tRAS(min)
  trc_ns: 47.06                       # H preset.xml
  tfaw_ns: 30                         # H preset.xml
  trefi_ns: 7800                      # calibrated: JEDEC DDR4 tREFI (<= 85 C); not in facts
  trfc_ns: 350                        # calibrated: JEDEC tRFC1 for 8 Gb dies (facts §3 rev 1.1 board: 8 Gb x16)
  twr_ns: 15                          # calibrated: JEDEC write recovery; not in facts
  # Spacing rules of JESD79-4 for DDR4-2133P with x8 devices (1 KB page; facts §3 preset: x8),
  # in tCK; not in facts: the JEDEC bins as Ramulator tabulates them (docs/calibration-method.md).
  tccd_s_cycles: 4                    # calibrated: JEDEC tCCD_S, column to column in other bank groups
  tccd_l_cycles: 6                    # calibrated: JEDEC tCCD_L = max(5 nCK, 5.355 ns), same bank group
  trrd_s_cycles: 4                    # calibrated: JEDEC tRRD_S (1 KB page) = max(4 nCK, 3.7 ns)
  trrd_l_cycles: 6                    # calibrated: JEDEC tRRD_L (1 KB page) = max(4 nCK, 5.3 ns)
  twtr_s_cycles: 3                    # calibrated: JEDEC tWTR_S = max(2 nCK, 2.5 ns)
  twtr_l_cycles: 8                    # calibrated: JEDEC tWTR_L = max(4 nCK, 7.5 ns)
  trtp_cycles: 8                      # calibrated: JEDEC tRTP = max(4 nCK, 7.5 ns)
  # Read to write: the write's column RL + BL/2 - WL + this after the read's (JESD79-4 tRTW with
  # the default 1 tCK write preamble: + 2 tCK; here 15 + 4 - 14 + 2 = 7 tCK).
  read_to_write_turnaround_cycles: 2  # calibrated: JEDEC DDR4 read-to-write bus turnaround (1 tCK preamble)
  bank_groups_count: 4                # H preset.xml (2 bank-group bits)
  banks_per_group_count: 4            # H preset.xml (2 bank bits) -> 16 banks
  row_bits: 15                        # H preset.xml
  column_bits: 10                     # H preset.xml
  queue_depth_entries: 32             # calibrated: controller CAM entries; not in facts
  # Fixed controller + PHY latency in front of the DRAM commands of every access. Calibrated from
  # the idle row-miss read of one BL8, 60 ns (L estimate, controller + DRAM, facts §10), less the
  # DRAM's own part at this board's timings: 60 - (tRCD + CL + BL/2) tCK = 60 - 34 x 0.9375 = 28.125 ns.
  # A parameter of its own, so that a sweep of CL, tRCD or tCK moves the idle read with them.
  ctrl_phy_overhead_ns: 28.125        # calibrated: from the facts §10 idle read of 60 ns (L), see above
  refresh_enabled: true               # H JEDEC DDR4: all-bank refresh every tREFI; false only for timing experiments
  # Reads before writes under congestion (M SPA-UG ch.6, facts §3) is modelled at the XPI
  # (axi_interconnect), not a parameter.

hp_port:
  # S_AXI_HP0..3_FPD through the AFI (facts §4, UG1085 "AXI Interface Programming").
  # Clock: clock.pl_clock_mhz (set hp_port.clock_mhz to clock the ports differently).
  data_width_bytes: 16                # H UG1085: 128 bit; Xilinx recommends 128 bit + BL16
  read_cmd_queue_depth_entries: 8     # H UG1085
  write_cmd_queue_depth_entries: 8    # H UG1085
  max_ids: 8                          # H UG1085: 8 unique IDs per port per channel
  issuing_capability_txns: 16         # H UG1085: programmable up to 16
  read_fifo_beats: 128                # H UG1085: 128 x 128 bit (2 KiB)
  write_fifo_beats: 128               # H UG1085: 128 x 128 bit (2 KiB)
  ps_max_burst_beats: 16              # H UG1085: AXI3 inside the PS, longer bursts are sliced
  pl_max_burst_beats: 256             # H AXI4 / XD099 (PL-side protocol checker)
  # AFI + CDC + switch latency each way, PL cycles. With these values an idle read's first beat
  # comes at 90 ns, below the facts' estimate (docs/timing-model.md §3).
  afi_request_latency_cycles: 2       # calibrated: fitted on Table 3 "Combination" (334.41 ms); facts §4 estimate 8 (L)
  afi_response_latency_cycles: 3      # calibrated: fitted with the request latency, round trip 5 (docs/calibration-method.md)
  # Calibration targets, not parameters: ARVALID -> first RVALID ~150 ns idle (L, 100-250 ns,
  # facts §4); write BRESP ~150 ns (L, facts §10). Spec constants, not parameters: no burst
  # crosses 4 KB (H AXI4); no early BRESP (H UG1085, BVALID from the DDR controller);
  # AxQOS forced to 0, best effort (H PG201 "DDR Traffic Class"). HP1 + HP2 share XPI4: see
  # axi_interconnect.hp_xpi_ports.

axi_interconnect:
  # PS side: HP ports -> XPI (DDRC AXI port) -> DDR, and APU -> M_AXI_HPM0_FPD (facts §3, §5).
  hp_xpi_ports: [3, 4, 4, 5]          # H UG1085 "PL-PS Interface Specifics": HP0 -> S3, HP1 + HP2 share XPI4, HP3 -> S5
  xpi_clock_mhz: 533.33               # calibrated: assumed = FPD switch TOPSW_MAIN (H preset.xml, facts §3); not in facts
  xpi_data_width_bytes: 16            # calibrated: 128-bit DDRC port assumed; not in facts
  xpi_arbitration_cycles: 1           # calibrated: one XPI cycle per burst; not in facts
  # HPM0 AXI-Lite path, APU -> PL slave and back, end to end (the slave's own cycles come on
  # top). The measurement includes the CDCs (~2 clocks per direction each, M) and the
  # AXI -> AXI-Lite bridge (>= 4 clocks, M) and a light register slice (H PG059), so those
  # are not separate parameters. PL side clock: clock.pl_clock_mhz (or axi_interconnect.pl_clock_mhz).
  hpm0_read_latency_ns: 300           # M Xilinx forum: 304 ns (R5 via HPM0_LPD @250 MHz) (facts §5)
  hpm0_write_latency_ns: 310          # M Xilinx forum: 314 ns (posted; the CPU stalls much less) (facts §5)
  hpm0_read_gap_cycles: 14            # M Xilinx forum: 14 PL clocks dead time between CPU reads (facts §5)
  hpm0_data_width_bytes: 16           # H UG1085: HPM0_FPD 32/64/128 bit (facts §5); protocol checker
  hpm0_max_burst_beats: 16            # H UG1085: at most BL16 (facts §5); protocol checker

address_map:
  # PL AXI slaves on M_AXI_HPM0_FPD (paper Fig. 17). Sizes are powers of two, bases aligned.
  hpm0_window_base_bytes: 0xA0000000  # H UG1085 "System Addresses": M_AXI_HPM0_FPD window
  hpm0_window_size_bytes: 0x10000000  # H UG1085: 256 MiB (0xA000_0000 - 0xAFFF_FFFF)
  axi_timer_base_bytes: 0xA0000000    # H design: Vivado address editor, first HPM0 segment
  axi_timer_size_bytes: 0x10000       # H design: 64 KiB, Vivado default segment for an AXI-Lite slave
  plen_control_base_bytes: 0xA0010000 # H design: Plen-Module s_axi_control
  plen_control_size_bytes: 0x10000    # H design: 64 KiB
  axi_bram_controller_base_bytes: 0xA0080000  # H design: AXI BRAM controller (APU reads results, paper §6)
  axi_bram_controller_size_bytes: 0x80000     # H design: 512 KiB, the pixel-classification LUT of a 512x512 frame (2 bytes/entry); the LUT word the APU reads must lie inside (a larger frame's LUT in BRAM may need more)

ps_driver:
  # Where the APU's bare-metal driver puts a frame's buffers in PS DDR (model/system/ps_driver.h):
  # the raw image at the base, the depth map and the census scratch after it, each on an alignment
  # boundary. The place decides which DDR rows and banks the HP reads and writes share.
  frame_buffers_base_bytes: 0x10000000      # M design: 256 MiB into the PS DDR, above the program and its heap at 0
  frame_buffer_alignment_bytes: 0x1000000   # M design: 16 MiB slots, a 2048 x 2048 frame's float32 depth map each

axi_lite:
  # HLS s_axilite control register map (facts §5). Data width 32 bit (H HLS s_axilite), a
  # spec constant (tlm/axi_extension.h axi_lite_width_bytes). The map is what HLS generates and
  # what the Plen-Module's control model implements: the elaboration checks these agree with it.
  ctrl_offset_bytes: 0x00             # H UG1399 "Controlling Hardware": ap_start/done/idle/ready, auto_restart
  gie_offset_bytes: 0x04              # H UG1399
  ier_offset_bytes: 0x08              # H UG1399
  isr_offset_bytes: 0x0C              # H UG1399 (toggle on write)
  args_offset_bytes: 0x10             # H UG1399: first argument
  arg_stride_bytes: 8                 # H UG1399: data word + reserved word per argument

gic:
  # Arm GIC-400 (GICv2) in the APU (facts §6, UG1085 "Interrupt Registers").
  # The next three are what the GIC model implements; the loader checks they agree with it.
  pl_irq_lines_count: 16              # H PG201: IRQ_F2P[15:0]
  pl_irq_gic_ids: [121, 122, 123, 124, 125, 126, 127, 128, 136, 137, 138, 139, 140, 141, 142, 143]  # H PG201
  irq_trigger: level                  # H UG1399: held until software toggles ISR[0]
  isr_entry_latency_baremetal_ns: 500     # calibrated: L estimate 300-1000 ns (facts §6)
  isr_entry_latency_linux_user_ns: 20000  # calibrated: L estimate 10-50 us, UIO wake-up (facts §6)
  software_stack: baremetal           # calibrated: the paper (§6) names no OS; bare metal assumed (baremetal | linux_user)

axi_timer:
  # AXI Timer (PG079). Counter clock = s_axi_aclk (M PG079, facts §7): clock.pl_clock_mhz,
  # 5 ns per tick at 200 MHz, unless axi_timer.clock_mhz is set.
  counter_width_bits: 32              # H PG079: each of the two timers counts 32 bits; cascaded, one 64-bit counter (the driver's)
  access_latency_cycles: 2            # calibrated: the slave's own AXI-Lite handshake; not in facts

axi_bram_controller:
  # AXI BRAM Controller (PG078) in front of a result BRAM (paper §6). Clock: clock.pl_clock_mhz
  # unless axi_bram_controller.clock_mhz is set.
  read_latency_cycles: 2              # calibrated: AXI AR -> BRAM address; not in facts
  write_latency_cycles: 1             # calibrated: not in facts

dsp:
  dsp48e2_count: 2520                 # H facts §1: DSP48E2 slices of the XCZU9EG (HLS report)

fabric:
  # A completely partitioned buffer is held in registers (UG1399 array_partition complete): its bits
  # are flip-flops, which the device must have (the rest of the design's registers are not counted).
  ff_count: 548160                    # H facts §1: CLB FFs of the XCZU9EG (HLS report)

bram:
  # UltraScale+ block RAM (facts §1, §2). The Plen-Module's buffers run at its clock (clock.pl_clock_mhz).
  # Ports and read latency are what the HLS schedule assumes for every buffer (II, loop depth).
  ramb36_count: 912                   # H HLS report: 912 RAMB36 = 1824 RAMB18 (facts §0)
  ramb36_capacity_bits: 36864         # H 36 Kib per RAMB36 (splittable into 2 x 18 Kib); checked against model/platform/bram.h
  port_count: 2                       # H UG573 / UG1393: true dual port, 1 access per port per cycle
  read_latency_cycles: 1              # H UG573 "Read Operation": 1, +1 with the output register
  output_register: true               # M, a choice: facts §2 gives 1 or 2 cycles (UG573, OREG); which one HLS binds is not in the facts. With it a read takes 2 cycles; without, Memory_Opt. takes 24.73 ms instead of 27.03 (docs/paper.md, Calibration)
  max_width_tdp_bits: 36              # H conversion methodology: 1Kx36 TDP (RAMB36); checked against bram.h
  max_width_sdp_bits: 72              # H conversion methodology: 512x72 SDP (RAMB36); checked against bram.h
  energy_per_access_pj: 15            # calibrated: L, DS512 Virtex-5 figures scaled to 16 nm (facts §9)

power:
  ps_w: 3.0                           # calibrated: L estimate 2.5-3.5 W, APU + DDR controller/PHY (facts §9)
  device_static_w: 0.75               # calibrated: L estimate 0.6-0.9 W (facts §9)
  ddr_energy_pj_per_bit: 15           # M/L Horowitz ISSCC'14 + Ramulator IDDs incl. I/O (facts §9); per bit of the whole BL8 bursts the DRAM moves
  pl_active_cycle_energy_pj: 14618    # calibrated: L, PL dynamic energy per busy stage-cycle, fitted on Table 5's 7.1 W (docs/paper.md)

hls:
  # Vitis HLS tool defaults the schedule assumes (facts §8) and adder-timing calibration (model/hls/adder.h).
  maxi_latency_cycles: 64             # H UG1399 "Options for Controlling AXI4 Burst Behavior"
  s_axilite_access_latency_cycles: 2  # calibrated: L, the s_axilite adapter's own handshake (the Plen-Module's control registers, as axi_timer's); not in facts
  # The other m_axi and dataflow defaults of UG1399 are knobs of the design, not of the platform,
  # and default to the tool's values there (docs/plen-module.md): max_read/write_burst_length 16
  # -> plen_module.memory.max_burst_beats; num_read/write_outstanding 16 -> plen_module.memory.max_outstanding;
  # config_dataflow -fifo_depth 2 / ping-pong 2 -> plen_module.channel_depth_slices.
  clock_uncertainty_fraction: 0.125   # M Vivado HLS's default, 12.5 % of the period (UG902; the tool Section 6 names); Vitis HLS's is 27 % (UG1399 set_clock_uncertainty; docs/plen-module.md)
  adder_level_delay_ns: 0.6           # calibrated: L, one level of the Hamming adder tree (LUT + CARRY8 + route)
  chain_delay_per_bit_ns: 0.6         # calibrated: L, one step of a sequential popcount chain
  compare_select_delay_ns: 0.6        # calibrated: L, one compare-and-select level of the minimum (LUT + CARRY8 + route, as an adder level)
