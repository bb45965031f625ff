# The paper's published figures (Bhatti & Greiner 2021, Table 3 and Table 5), at 200 MHz, for
# comparison only: the model never reads them. One entry per design file of this directory.
# fitted: whether the row was used to fit a calibrated platform constant (docs/paper.md).
rows:
  - {file: 01_bs1pp_bs2pp_bs1ct.yaml, name: "BS1pp,BS2pp,BS1ct", paper_ms: 1121.25, paper_max_latency_clocks: 3.64e9, paper_bpr_percent: 18.36, paper_abs_rel: 0.146, paper_luts: 15628, paper_ffs: 19623, paper_bram18k: 10, paper_dsp: 16, fitted: false}
  - {file: 02_bs2bc_temporal.yaml, name: "BS2bc, Temporal", paper_ms: 726.96, paper_max_latency_clocks: 1.34e9, paper_bpr_percent: 18.36, paper_abs_rel: 0.146, paper_luts: 16986, paper_ffs: 20520, paper_bram18k: 10, paper_dsp: 16, fitted: false}
  - {file: 03_bs3bc_temporal.yaml, name: "BS3bc, Temporal", paper_ms: 604.06, paper_max_latency_clocks: 1.85e9, paper_bpr_percent: 18.36, paper_abs_rel: 0.146, paper_luts: 14845, paper_ffs: 19094, paper_bram18k: 10, paper_dsp: 15, fitted: false}
  - {file: 04_bs3bc_spatial.yaml, name: "BS3bc, Spatial", paper_ms: 600.33, paper_max_latency_clocks: 1.85e9, paper_bpr_percent: 18.36, paper_abs_rel: 0.146, paper_luts: 18291, paper_ffs: 21619, paper_bram18k: 10, paper_dsp: 40, fitted: false}
  - {file: 05_bs2bc_spatial.yaml, name: "BS2bc, Spatial", paper_ms: 562.62, paper_max_latency_clocks: 2.08e8, paper_bpr_percent: 18.54, paper_abs_rel: 0.145, paper_luts: 18896, paper_ffs: 21811, paper_bram18k: 5, paper_dsp: 16, fitted: false}
  - {file: 06_combination.yaml, name: "Combination", paper_ms: 334.41, paper_max_latency_clocks: 1.41e7, paper_bpr_percent: 18.36, paper_abs_rel: 0.146, paper_luts: 20900, paper_ffs: 25150, paper_bram18k: 5, paper_dsp: 13, fitted: true}
  - {file: 07_hamm_distance.yaml, name: "Hamm_Distance", paper_ms: 311.11, paper_max_latency_clocks: 1.41e7, paper_bpr_percent: 18.37, paper_abs_rel: 0.146, paper_luts: 21446, paper_ffs: 25085, paper_bram18k: 10, paper_dsp: 267, fitted: false}
  - {file: 08_memory_opt.yaml, name: "Memory_Opt.", paper_ms: 27.18, paper_max_latency_clocks: 6.72e6, paper_bpr_percent: 18.45, paper_abs_rel: 0.147, paper_luts: 29412, paper_ffs: 28769, paper_bram18k: 1797, paper_dsp: 272, fitted: true}
final:   # Table 5, FPGA MPSoC
  file: 08_memory_opt.yaml
  paper_ms: 27
  paper_fps: 37
  paper_power_w: 7.1
  paper_fps_per_w: 5.21
  pc: {ms: 88, fps: 11, power_w: 85.1, fps_per_w: 0.13}
  jetson_xavier_nx: {ms: 34, fps: 29, power_w: 13.4, fps_per_w: 2.19}
