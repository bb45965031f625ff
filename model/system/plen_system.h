#pragma once
// Fig. 17 as one simulation: the ZCU102 PS side, the Plen-Module in the PL, and the APU driver.
// run_frame() elaborates it once (SystemC allows one elaboration per process), loads the raw
// image into DDR, runs the driver to the end, and returns the report.
#include <optional>
#include <string>

#include <nlohmann/json.hpp>
#include <systemc>

#include "model/trace/vcd_sink.h"
#include "kernels/calibration.h"
#include "kernels/image_io.h"
#include "kernels/plane.h"
#include "model/config/config.h"
#include "model/plen/plen_module.h"
#include "model/system/build_errors.h"
#include "model/platform/axi_bram_controller.h"
#include "model/system/ps_driver.h"
#include "model/system/zcu102_platform.h"
#include "model/trace/tx_trace.h"

namespace plensim::system {

class plen_system : public sc_core::sc_module {
public:
    plen_system(sc_core::sc_module_name name, const config::Config& cfg, const plen::PlenDesign& design,
                const plen::OperatorLatencies& ops, const Calibration& calibration, int width, int height);

    zcu102_platform platform;
    plen::plen_module plen;
    platform::axi_bram_controller bram_controller;   // APU access to the result buffer (Fig. 17)
    ps_driver driver;

    void load_image(const GreyImage& image);   // untimed: the frame is in DDR before the driver starts
    DepthMap read_depth_map();                  // untimed read-back of the output buffer
    void trace(trace::vcd_sink* vcd);
    std::uint64_t driver_probe_offset() const { return driver.params().result_probe_offset_bytes; }

private:
    // Throws InputError when the frame's buffers do not fit in the DDR.
    // Names the DDR geometry key when one was set on the command line or in the design file.
    static ps_driver_params driver_params(const config::Config& cfg, const platform::platform_params& p,
                                          std::uint64_t ddr_capacity_bytes, const plen::frame_context& frame,
                                          unsigned lut_entry_bytes);
};

struct frame_inputs {
    GreyImage image;
    Calibration calibration;
    std::optional<DepthMap> truth;
    nlohmann::json description;
    // Directory of the functional cache (kernels/functional_cache.h), "" = none: with it, a frame
    // whose image, calibration and algorithm were simulated before reuses that frame's data and
    // trip counts, and only the timing is simulated again.
    std::string functional_cache_dir{};
};

struct frame_outputs {
    nlohmann::json report;      // report.json
    std::string table;          // the same for people
    DepthMap depth;             // read back from DDR
    bool golden_equal = false;  // depth, census, matches and work counters equal the golden model's
};

// The first check a run starts with: InputError for a key of `cfg` the model does not read, and
// with build_errors::report for a design that cannot be built or does not fit the device. Elaborates SystemC modules, so a
// process can do it once: sweeps and `plensim paper` call it in forked children
// (apps/commands.h keys_error_in_child).
void check_keys_read(const config::Config& cfg, const frame_inputs& inputs, build_errors on_build_error = build_errors::pass);

// The same elaboration and checks, and what they decide without simulating, as report.json has it:
// design, bram18k (and per buffer), census_buffer_slices, validity_lut, dsp48e2, schedule,
// hls_estimate_cycles, with the device's bram18k_available and dsp48e2_available. `plensim check`.
nlohmann::json describe_design(const config::Config& cfg, const frame_inputs& inputs);

// The files run_frame writes while it simulates, renamed to `vcd_path` and `trace_tx_path` when the
// run succeeds (and removed when it fails): what an interrupted run must remove.
std::vector<std::string> partial_output_files(const std::string& vcd_path, const std::string& trace_tx_path);
// The staged file the run writes the functional cache through (`in.functional_cache_dir`), for
// removal if a signal ends the run while it writes; "" without a cache or for a design it refuses.
std::string functional_cache_staging_file(const config::Config& cfg, const frame_inputs& in);

// Simulates one frame end to end. `vcd_path` empty: no trace (and no tracing cost); `vcd_signals`,
// shell patterns over the signals' dotted names, selects what goes into it (none: every signal; a
// pattern that matches no signal is an InputError before the run). `trace_tx_path` non-empty: a Chrome/Perfetto transaction trace (model/trace/tx_trace.h, docs/traces.md),
// at most `trace_tx_event_limit` events (0 = all); like the VCD it only appears when the run succeeds.
// `trace_tx_growth` is told once if that trace grows past its size. With `traces_into`, the
// finished traces are not renamed here but adopted into that set, to appear with the caller's
// other outputs when it commits them (or not at all).
frame_outputs run_frame(const config::Config& cfg, const frame_inputs& inputs, const std::string& vcd_path = "",
                        const std::string& trace_tx_path = "", std::uint64_t trace_tx_event_limit = 0,
                        const trace::growth_warning& trace_tx_growth = {}, const std::vector<std::string>& vcd_signals = {},
                        OutputFileSet* traces_into = nullptr);

}  // namespace plensim::system
