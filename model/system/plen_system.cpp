#include "model/system/plen_system.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cerrno>
#include <chrono>
#include <filesystem>
#include <optional>
#include <memory>
#include <cstdio>
#include <cstring>
#include <sstream>

#include "kernels/depth.h"
#include "kernels/errors.h"
#include "kernels/functional_cache.h"
#include "kernels/golden.h"
#include "kernels/image_io.h"
#include "kernels/metrics.h"
#include "kernels/report_json.h"
#include "model/plen/best_match_stage.h"
#include "model/plen/census_stage.h"
#include "model/system/schedule_text.h"
#include "model/trace/tx_trace.h"
#include "plensim_source_fingerprint.h"   // generated (cmake/source_fingerprint.cmake)

namespace plensim::system {
namespace {

// " (key at file:line)" for the platform key a device count came from, so a resource error says
// where the device's side of it is set; nothing when the key is not in the configuration.
std::string device_count_origin(const config::Config& cfg, const std::string& key) {
    return cfg.has(key) ? " (" + key + " at " + cfg.origin(key).to_string() + ")" : "";
}

// Of the keys that size one buffer, the one the user most likely changed, as "origin: key 'k'": set
// on the command line (a --set, a sweep's point, whose line the sweep then names), else in the
// design file itself, else in an included file (the design's own section when none is set). A tie
// goes to the first key listed. min_rank 1 leaves out keys set only in an included file ("" then).
std::string likely_change(const config::Config& cfg, std::initializer_list<std::string> keys, int min_rank = 0) {
    std::string best;
    int best_rank = min_rank - 1;
    for (const std::string& key : keys) {
        if (!cfg.has(key)) continue;
        const config::Origin o = cfg.origin(key);
        const int rank = o.file == config::kCommandLineOrigin ? 2 : o.file == cfg.file() ? 1 : 0;
        if (rank > best_rank) best = o.to_string() + ": key '" + key + "'", best_rank = rank;
    }
    return best.empty() && min_rank == 0 ? cfg.origin("plen_module").to_string() : best;
}

// The pixel the APU reads back: the centre of lens (0, 0) clamped to the frame. That is most often
// the middle of a micro-image; a cropped frame's lens (0, 0) may lie off it, and then any pixel
// serves, as the read is compared with the LUT entry whatever it holds.
std::uint64_t probe_pixel(const plen::frame_context& f) {
    const Vec2 c = f.lattice.origin_px();
    const auto x = static_cast<std::uint64_t>(std::clamp(static_cast<int>(std::lround(c.x)), 0, f.width - 1));
    const auto y = static_cast<std::uint64_t>(std::clamp(static_cast<int>(std::lround(c.y)), 0, f.height - 1));
    return y * static_cast<std::uint64_t>(f.width) + x;
}

}  // namespace

ps_driver_params plen_system::driver_params(const config::Config& cfg, const platform::platform_params& p,
                                            std::uint64_t ddr_capacity_bytes, const plen::frame_context& frame,
                                            unsigned lut_entry_bytes) {
    const int width = frame.width, height = frame.height;
    const std::uint64_t probe_pixel = plensim::system::probe_pixel(frame);
    ps_driver_params d;
    d.image_addr = p.ps_driver_memory.frame_buffers_base_bytes;
    const frame_buffer_layout buffers = lay_out_frame_buffers(
        d.image_addr, p.ps_driver_memory.frame_buffer_alignment_bytes,
        static_cast<std::uint64_t>(width) * static_cast<std::uint64_t>(height), static_cast<unsigned>(frame.census_code_bytes()));
    if (buffers.end_addr > ddr_capacity_bytes) {
        // The DDR's size is its geometry, the buffers' place the driver's: name the key the user
        // changed, if one was.
        const std::string d4 = "ddr4_controller.", drv = "ps_driver.";
        const std::string changed =
            likely_change(cfg, {drv + "frame_buffers_base_bytes", drv + "frame_buffer_alignment_bytes", d4 + "row_bits",
                                d4 + "column_bits", d4 + "bank_groups_count", d4 + "banks_per_group_count", d4 + "bus_width_bytes"},
                          1);
        const std::string what = "the " + std::to_string(width) + "x" + std::to_string(height) +
                                 " frame's buffers (image, depth map, census codes) end at byte " + std::to_string(buffers.end_addr) +
                                 " of the PS DDR, which has " + std::to_string(ddr_capacity_bytes) +
                                 " bytes (ddr4_controller: bus_width_bytes x 2^(row_bits + column_bits) x bank_groups_count x "
                                 "banks_per_group_count)";
        if (!changed.empty()) throw LocatedInputError(changed + ": " + what);
        throw InputError(what);
    }
    d.depth_addr = buffers.depth_addr;
    d.census_scratch_addr = buffers.census_scratch_addr;
    d.timer_base_addr = p.address_map.axi_timer.base_bytes;
    d.plen_control_base_addr = p.address_map.plen_control.base_bytes;
    d.bram_controller_base_addr = p.address_map.axi_bram_controller.base_bytes;
    // The word of the validity LUT (entries of lut_entry_bytes each; 0: no LUT) that holds probe_pixel,
    // or the last whole word the LUT and the controller's address window both hold: a LUT whose
    // bytes are not a whole number of words ends inside its last word (a lens (0, 0) past the
    // frame's last pixel), and the platform's window is the paper's, sized for a 512 x 512 frame
    // (check_slave_windows: it holds at least a word).
    const std::uint64_t window_bytes = p.address_map.axi_bram_controller.size_bytes;
    const std::uint64_t lut_bytes = static_cast<std::uint64_t>(width) * static_cast<std::uint64_t>(height) * lut_entry_bytes;
    const std::uint64_t readable_bytes = std::min(lut_bytes, window_bytes);
    d.result_probe_offset_bytes =
        readable_bytes >= 4 ? std::min(probe_pixel * lut_entry_bytes, readable_bytes - 4) & ~std::uint64_t{3} : 0;
    d.width = static_cast<std::uint32_t>(width);
    d.height = static_cast<std::uint32_t>(height);
    d.timer_clock_mhz = p.axi_timer.clock_mhz;
    return d;
}

plen_system::plen_system(sc_core::sc_module_name name, const config::Config& cfg, const plen::PlenDesign& design,
                         const plen::OperatorLatencies& ops, const Calibration& calibration, int width, int height)
    : sc_module(name), platform("zcu102", cfg), plen("plen_module", design, ops, calibration, width, height,
                                                      plen::DeviceBudget{platform.params().bram_device.bram18k_available(),
                                                                         platform.params().fabric_device.ff_count}),
      bram_controller("axi_bram_controller", platform.params().axi_bram_controller),
      driver("apu", driver_params(cfg, platform.params(), platform.ddr().capacity_bytes(), plen.frame(), plen.validity_lut_entry_bytes()),
             platform.gic(),
             [this](tlm::tlm_generic_payload& gp, sc_core::sc_time& delay) { platform.apu->b_transport(gp, delay); }) {
    for (int n = 0; n < 4; ++n)
        if (plen.m_axi[static_cast<std::size_t>(n)])
            plen.m_axi[static_cast<std::size_t>(n)]->bind(platform.hp_port_socket(n));
    platform.bind_plen_control(plen.s_axi_control());
    platform.bind_bram_controller(bram_controller.s_axi);
    bram_controller.bram_port.bind(plen.result_bram_port());
    plen.interrupt(platform.irq_line(static_cast<int>(driver.params().irq_f2p_line)));
}

void plen_system::load_image(const GreyImage& image) {
    // The PS stores the frame in the layout the accelerator reads (Fig. 15b for column blocks).
    std::vector<std::uint8_t> stored(image.data.size());
    plen::frame_element_cursor at(plen.frame(), 0);
    for (std::size_t offset = 0; offset < stored.size(); ++offset, at.next()) stored[offset] = image.data[at.pixel()];
    platform.ddr_write_dbg(driver.params().image_addr, stored.data(), stored.size());
}

DepthMap plen_system::read_depth_map() {
    const plen::frame_context& f = plen.frame();
    // Stored in the design's depth-map layout (plen::depth_map_by_slices): back to row-major for the user.
    std::vector<float> stored(static_cast<std::size_t>(f.width) * f.height);
    platform.ddr_read_dbg(driver.params().depth_addr, stored.data(), stored.size() * sizeof(float));
    DepthMap d(f.width, f.height, 0.0f);
    if (plen::depth_map_by_slices(f)) {
        for (std::size_t e = 0; e < stored.size(); ++e) d.data[plen::depth_pixel_at_element(f, e)] = stored[e];
        return d;
    }
    plen::frame_element_cursor at(f, 0);
    for (std::size_t e = 0; e < stored.size(); ++e, at.next()) d.data[at.pixel()] = stored[e];
    return d;
}

void plen_system::trace(trace::vcd_sink* vcd) {
    platform.trace(vcd);
    plen.trace(vcd);
}

namespace {

nlohmann::json stage_json(const plen::stage_stats& s, const sc_core::sc_time& clock) {
    return {{"busy_cycles", s.busy_cycles},
            {"stall_cycles", s.stall_cycles},
            {"blocked_cycles", s.blocked_cycles},
            {"idle_cycles", s.idle_cycles},
            {"iterations", s.iterations},
            {"achieved_ii", s.achieved_ii()},
            {"transactions", s.transactions},
            {"bytes", s.bytes},
            {"start_cycle", static_cast<std::uint64_t>(s.start_time / clock + 0.5)},
            {"end_cycle", static_cast<std::uint64_t>(s.end_time / clock + 0.5)}};
}

nlohmann::json loop_json(const plen::LoopTiming& t) {
    nlohmann::json j = {{"pipelined", t.pipelined}, {"depth_cycles", t.depth_cycles}};
    if (t.pipelined) {
        j["ii"] = t.ii.ii;
        j["ii_reason"] = t.ii.describe();
    }
    return j;
}

bool equal_work(const PixelWork& a, const PixelWork& b) {
    return a.targets_visited == b.targets_visited && a.targets_present == b.targets_present &&
           a.candidates_compared == b.candidates_compared && a.groups_visited == b.groups_visited && a.stop == b.stop;
}

}  // namespace

namespace {

// The elaborated system for `cfg` on a frame of this calibration and size, after the checks every
// run needs: every key read by the model, the buffers within the device's BRAM, the data path
// within its DSPs. InputError naming the file (and key) otherwise.
struct elaborated_system {
    plen::PlenDesign design;
    plen::OperatorLatencies ops;
    std::unique_ptr<plen_system> top;
    unsigned bram18k_available = 0, dsp48e2_available = 0;   // the device's
    std::uint64_t ff_available = 0;
    plen::DspUse dsp;                                        // the data path's
};

// A design note about the fixed-point format, at the line that gives its integer bits (else the
// arithmetic's): the key to change when the depths saturate.
std::string fixed_point_note(const config::Config& cfg, const std::string& what) {
    const std::string key = "plen_module.algorithm.fixed_integer_bits";
    const std::string at = cfg.has(key) ? cfg.declared_origin(key).to_string() : cfg.declared_origin("plen_module.algorithm.arithmetic").to_string();
    return at + ": key '" + key + "': " + what;
}

// An unroll factor above its loop's trip count on this camera unrolls the loop fully, as HLS does
// (UG1399 "pragma HLS unroll"; plen_schedule.cpp clamps it): say so rather than schedule it silently.
std::vector<std::string> unroll_factor_notes(const config::Config& cfg, const plen::PlenDesign& design, const SearchPlan& plan) {
    std::vector<std::string> notes;
    const auto note_if_above = [&](const std::string& key, int factor, int trip_count, const std::string& what) {
        if (factor <= trip_count || !cfg.has(key)) return;
        notes.push_back(cfg.declared_origin(key).to_string() + ": key '" + key + "' is " + std::to_string(factor) + ", more than this camera's " +
                        std::to_string(trip_count) + " " + what + ": the loop is unrolled fully (factor " + std::to_string(trip_count) + ")");
    };
    const plen::BestMatchDesign& bm = design.best_match;
    if (!bm.target_loop.pipelined)   // a pipelined target loop unrolls the candidates anyway (a note of its own)
        note_if_above("plen_module.best_match.candidate_loop.unroll_factor", bm.candidate_loop.unroll_factor,
                      plan.candidates_per_target, "candidates a target (M, Eq. 15)");
    note_if_above("plen_module.best_match.target_loop.unroll_factor", bm.target_loop.unroll_factor,
                  std::max(1, static_cast<int>(plan.targets.size())), "targets a pixel");
    return notes;
}

// A distance of 2 halves the early-termination recurrence's bound on the target loop's II,
// ceil(latency / distance) (UG1399, loop-carried dependencies): one of a single cycle stays 1, so
// the key then changes nothing (a rolled target loop has its own note, plen_design.cpp).
std::vector<std::string> early_termination_distance_notes(const config::Config& cfg, const plen::PlenDesign& design,
                                                          const plen::StageSchedule& schedule) {
    const std::string key = "plen_module.best_match.early_termination_distance";
    const plen::BestMatchDesign& bm = design.best_match;
    const int cycles = schedule.early_termination_recurrence_cycles;
    if (!bm.target_loop.pipelined || bm.early_termination_distance <= 1 || !plen::set_by_the_design_itself(cfg, key) || cycles > 1)
        return {};
    return {cfg.declared_origin(key).to_string() + ": key '" + key + "' has no effect: the recurrence it divides takes " +
            std::to_string(cycles) + (cycles == 1 ? " cycle" : " cycles") + " (hls_operators.compare_cycles), whose bound on the target loop's II is " +
            std::to_string(cycles) + " at any distance"};
}

// Every HPM0 slave's address window holds what the APU reaches through it: the timer's and the
// Plen-Module's registers, and the result word it reads through the AXI BRAM controller (Section 6).
void check_slave_windows(const config::Config& cfg, const plen_system& top) {
    const platform::address_map_params& map = top.platform.params().address_map;
    const auto require = [&](const char* slave, std::uint64_t size, std::uint64_t needed, const std::string& what) {
        if (size >= needed) return;
        cfg.fail_key(std::string("address_map.") + slave + "_size_bytes",
                     platform::hex_text(size) + " bytes cannot hold the " + platform::hex_text(needed) + " bytes of " + what);
    };
    require("axi_timer", map.axi_timer.size_bytes, platform::axi_timer_reg::map_end, "the AXI Timer's registers (PG079)");
    require("plen_control", map.plen_control.size_bytes, plen::plen_reg::map_end,
            "the Plen-Module's s_axilite registers (control, interrupts and five 64-bit arguments, UG1399)");
    require("axi_bram_controller", map.axi_bram_controller.size_bytes, top.driver_probe_offset() + 4,
            "the 32-bit result word the APU reads through the AXI BRAM controller");
}

// The axi_lite.* keys document the register map HLS generates for the Plen-Module (UG1399), which
// its control model and the driver implement (plen::plen_reg): they must agree with it.
void check_register_map(const config::Config& cfg, const platform::axi_lite_params& lite) {
    namespace reg = plen::plen_reg;
    const struct {
        const char* key;
        std::uint64_t given, implemented;
    } offsets[] = {{"axi_lite.ctrl_offset_bytes", lite.ctrl_offset_bytes, reg::ctrl},
                   {"axi_lite.gie_offset_bytes", lite.gie_offset_bytes, reg::gie},
                   {"axi_lite.ier_offset_bytes", lite.ier_offset_bytes, reg::ier},
                   {"axi_lite.isr_offset_bytes", lite.isr_offset_bytes, reg::isr},
                   {"axi_lite.args_offset_bytes", lite.args_offset_bytes, reg::image_addr},
                   {"axi_lite.arg_stride_bytes", lite.arg_stride_bytes, reg::arg_stride}};
    for (const auto& o : offsets)
        if (o.given != o.implemented)
            cfg.fail_key(o.key, "expected " + platform::hex_text(o.implemented) +
                                    " (the HLS register map the Plen-Module's control model implements, model/plen/plen_control.h), got '" +
                                    platform::hex_text(o.given) + "'");
}

// Held by pointer, so that the modules may keep references to the design and the latencies.
std::unique_ptr<elaborated_system> elaborate_checked(const config::Config& cfg, const frame_inputs& in) {
    // A design file without the platform would otherwise fail on the first platform key it lacks.
    if (!cfg.has("clock") && !cfg.has("ddr4_controller") && !cfg.has("hp_port"))
        throw InputError(cfg.file() +
                         ": no platform (no clock, ddr4_controller or hp_port section): a design file includes the platform "
                         "files, e.g. include: [<configs>/platform/zcu102.yaml, <configs>/platform/hls_operators.yaml], or a "
                         "design that does (include: <configs>/designs/final.yaml)");
    auto sys = std::make_unique<elaborated_system>();
    sys->design = plen::plen_design_from_config(cfg);
    sys->ops = plen::operator_latencies_from_config(cfg);
    const plen::PlenDesign& design = sys->design;
    const plen::OperatorLatencies& ops = sys->ops;
    std::unique_ptr<plen_system>& top_owner = sys->top;
    try {
        top_owner = std::make_unique<plen_system>("system", cfg, design, ops, in.calibration, in.image.width,
                                                  in.image.height);
    } catch (const LocatedInputError&) {   // already names the key's file and line
        throw;
    } catch (const InputError& e) {   // the design does not fit this frame: name the design file
        throw InputError(cfg.file() + ": " + e.what());
    }
    plen_system& top = *top_owner;
    cfg.check_all_used();   // a misspelt key is an error, not a silent default
    check_register_map(cfg, top.platform.params().axi_lite);
    sys->bram18k_available = top.platform.params().bram_device.bram18k_available();
    const unsigned available = sys->bram18k_available;
    if (top.plen.bram18k() > available) {
        std::string parts;   // the buffers, largest first, so the user sees what to shrink
        std::vector<std::pair<unsigned, std::string>> sizes;
        std::string census_banks;   // how the census buffer's size comes about, when it is the largest
        unsigned lut_bram18k = 0;
        for (const plen::plen_buffer& b : top.plen.buffers()) {
            sizes.emplace_back(b.array->bram18k(), b.name);
            if (b.name == "validity_lut") lut_bram18k = b.array->bram18k();
            if (b.name != "census_buffer") continue;
            // Its bits alone, packed without any partitioning, against the whole device: a frame
            // whose C0 slices do not fit even so (a tall frame, a large lens) needs the codes in DDR.
            std::uint64_t ramb18_bits = 0;   // the RAMB18's capacity, from its aspect ratios (2K x 9)
            for (const platform::bram_aspect& a : platform::bram_aspects(platform::bram_kind::ramb18))
                ramb18_bits = std::max<std::uint64_t>(ramb18_bits, std::uint64_t{a.depth} * a.width_bits);
            const std::uint64_t packed = (b.array->params().depth * b.array->params().width_bits + ramb18_bits - 1) / ramb18_bits;
            const std::uint64_t others = top.plen.bram18k() - b.array->bram18k();
            // Slices along the frame's shorter side make the buffer smaller: say so when the scan runs along the longer one.
            const plen::frame_context& f = top.plen.frame();
            const int other_slice_px = f.row_major() ? f.height : f.width;
            const std::string shorter_scan =
                other_slice_px < f.slice_length() && !design.scan_auto
                    ? std::string(", or scan along its shorter side (plen_module.scan_order: ") + (f.row_major() ? "column_major" : "row_major") +
                          ", slices of " + std::to_string(other_slice_px) + " px; auto takes it when it fits)"
                    : std::string();
            if (packed + others > available)
                census_banks = "; the census buffer's " + std::to_string(b.array->params().depth) + " words of " +
                               std::to_string(b.array->params().width_bits) + " bits (C0 slices of the frame) need at least " +
                               std::to_string(packed) + " BRAM_18K however they are banked: keep the codes in DDR "
                               "(plen_module.best_match.census_storage: ddr) for this frame" + shorter_scan;
            else if (b.array->banks() > 1)
                census_banks = "; the census buffer's " + std::to_string(b.array->banks()) + " banks of " +
                               std::to_string(b.array->bank_depth()) + " x " + std::to_string(b.array->params().width_bits) +
                               "-bit words (code and lens label) take " + std::to_string(b.array->bram18k() / b.array->banks()) +
                               " BRAM_18K each: fewer banks (buffer_partition_*_factor, or auto to choose them) or a "
                               "narrower code (census_window) shrink it";
        }
        std::sort(sizes.rbegin(), sizes.rend());
        for (const auto& [n, name] : sizes) parts += (parts.empty() ? "" : ", ") + name + " " + std::to_string(n);
        // Point at the key of the largest buffer: the LUT's switch, C0 for the census buffer, the
        // channel's depth for the match channel; and say how to shrink that buffer.
        const std::string& largest = sizes.front().second;
        const bool lut_largest = largest == "validity_lut";
        // Suggest moving the LUT out of BRAM only where that alone makes the design fit.
        const bool lut_move_fits = lut_bram18k > 0 && top.plen.bram18k() - lut_bram18k <= available;
        const std::string bm = "plen_module.best_match.";
        std::string at = lut_largest ? likely_change(cfg, {bm + "validity_lut_in_bram"})
                                     // the banks first: their count is what most often outgrows the device
                                     : likely_change(cfg, {bm + "buffer_partition_positions_factor", bm + "buffer_partition_slices_factor",
                                                           bm + "buffer_partition", bm + "buffer_slices",
                                                           "plen_module.algorithm.census_window", bm + "census_storage"});
        std::string hint = lut_largest && lut_move_fits ? "" : census_banks;
        if (largest == "match_channel") {
            at = likely_change(cfg, {"plen_module.channel_depth_slices"});
            hint = "; the match channel holds channel_depth_slices = " + std::to_string(design.channel_depth_slices) +
                   " slices of results (" + std::to_string(sizes.front().first) + " BRAM_18K): a shallower channel shrinks it";
        }
        throw InputError(at +
                         ": the design's buffers need " + std::to_string(top.plen.bram18k()) + " BRAM_18K (" + parts +
                         "), the device has " + std::to_string(available) +
                         (cfg.has("bram.ramb36_count") ? " (2 per RAMB36 of bram.ramb36_count at " + cfg.origin("bram.ramb36_count").to_string() + ")"
                                                       : std::string()) +
                         (lut_move_fits ? "; for a frame this size leave the validity LUT out of BRAM "
                                          "(plen_module.best_match.validity_lut_in_bram: false)"
                                        : "") +
                         hint);
    }

    // A completely partitioned buffer is registers, not BRAM: its bits must fit the device's flip-flops.
    sys->ff_available = top.platform.params().fabric_device.ff_count;
    if (top.plen.register_bits() > sys->ff_available) {
        std::string parts;
        for (const plen::plen_buffer& b : top.plen.buffers())
            if (b.array->register_bits() > 0)
                parts += (parts.empty() ? "" : ", ") + b.name + " " + std::to_string(b.array->params().depth) + " words x " +
                         std::to_string(b.array->params().width_bits) + " bits";
        const std::string partition_key = "plen_module.best_match.buffer_partition";
        throw InputError((cfg.has(partition_key) ? cfg.declared_origin(partition_key).to_string() + ": key '" + partition_key + "'" : cfg.file()) +
                         ": the design's completely partitioned buffers need " +
                         std::to_string(top.plen.register_bits()) + " flip-flops as registers (" + parts + "), the device has " +
                         std::to_string(sys->ff_available) + device_count_origin(cfg, "fabric.ff_count") +
                         "; partition them cyclic or block into BRAM banks instead");
    }

    sys->dsp48e2_available = top.platform.params().dsp_device.dsp48e2_count;
    sys->dsp = top.plen.dsp48e2();
    const unsigned dsp_available = sys->dsp48e2_available;
    const plen::DspUse& dsp = sys->dsp;
    if (dsp.total() > static_cast<int>(dsp_available))
        throw InputError(cfg.file() + ": the design's data path needs " +
                         std::to_string(dsp.total()) + " DSP48E2 (pre-processing " +
                         std::to_string(dsp.lens_grid + dsp.pixel_classify) + ", depth " + std::to_string(dsp.depth) +
                         "), the device has " + std::to_string(dsp_available) + device_count_origin(cfg, "dsp.dsp48e2_count"));
    check_slave_windows(cfg, top);   // after the fit: a LUT too large for the device is that first
    return sys;
}

}  // namespace

namespace {

// What the elaboration alone decides: the design and its input, resources, the resolved `auto`
// choices, the static schedule and the HLS-style estimate.
void add_static_report(nlohmann::json& r, const elaborated_system& sys, const config::Config& cfg, const frame_inputs& in) {
    const plen_system& top = *sys.top;
    const plen::frame_context& f = top.plen.frame();
    const plen::PlenDesign& design = f.design;
    const plen::DspUse& dsp = sys.dsp;
    r["design"] = {{"name", sys.design.name}, {"paper_section", sys.design.paper_section}, {"config_hash", cfg.hash_hex()}};
    r["design_notes"] = sys.design.notes;   // keys set that have no effect in this design
    for (const std::string& note : unroll_factor_notes(cfg, design, f.plan)) r["design_notes"].push_back(note);
    for (const std::string& note : early_termination_distance_notes(cfg, design, f.schedule)) r["design_notes"].push_back(note);
    if (const plen::BestMatchDesign& bm = design.best_match; bm.buffer_partition_fell_back) {
        const std::string key = "plen_module.best_match.buffer_partition_fallback_auto";
        char text[512];
        std::snprintf(text, sizeof text,
                      "%s: key '%s': the design's %d x %d banks do not fit the device on this %dx%d frame; the census buffer is "
                      "banked %d x %d instead, as buffer_partition_*_factor: auto chooses",
                      cfg.declared_origin(key).to_string().c_str(), key.c_str(), bm.buffer_partition_given_factors.first,
                      bm.buffer_partition_given_factors.second, f.width, f.height, bm.buffer_partition_slices_factor,
                      bm.buffer_partition_positions_factor);
        r["design_notes"].push_back(text);
    }
    // A fixed point too narrow for the depths this camera's search gives: they saturate.
    if (const std::string saturation = fixed_point_saturation(f.plan, f.calibration, design.algorithm); !saturation.empty())
        r["design_notes"].push_back(fixed_point_note(cfg, saturation));
    r["input"] = in.description;
    r["clock_mhz"] = sys.design.clock_mhz;
    r["bram18k"] = top.plen.bram18k();
    r["bram18k_available"] = sys.bram18k_available;
    r["buffer_register_bits"] = top.plen.register_bits();   // completely partitioned buffers, as flip-flops
    r["ff_available"] = sys.ff_available;
    nlohmann::json buffers = nlohmann::json::array();
    for (const plen::plen_buffer& b : top.plen.buffers())
        buffers.push_back({{"name", b.name},
                           {"bram18k", b.array->bram18k()},
                           {"banks", b.array->banks()},
                           {"register_bits", b.array->register_bits()},
                           {"ports_per_cycle", b.array->ports_per_cycle()}});
    r["bram_buffers"] = buffers;
    if (f.design.best_match.census_storage == plen::CensusStorage::bram) {   // C0 and the banks, resolved when `auto`
        r["census_buffer_slices"] = f.design.best_match.buffer_slices;
        r["census_reach_slices"] = f.census_reach_slices();   // what C0 must hold (Fig. 16)
        r["census_buffer_partition"] = {{"type", plen::partition_type_name(f.design.best_match.buffer_partition)},
                                        {"slices_factor", plen::census_buffer_slices_factor(f.design.best_match)},
                                        {"positions_factor", plen::census_buffer_positions_factor(f.design.best_match)}};
        // The design's positions factor exceeded this frame's slices, so the slice is completely partitioned.
        if (const int given = f.design.best_match.buffer_partition_positions_factor_given; given > 0) {
            r["census_buffer_partition"]["positions_factor_given"] = given;
            r["census_buffer_partition"]["positions_factor_given_at"] = f.design.best_match.buffer_partition_positions_factor_origin;
        }
    }
    // Where the reference pixel's validity comes from (resolved when `auto`): the LUT in BRAM, or the
    // label beside its census code (in the census buffer's or lens buffer's words, or read with the code from DDR).
    r["validity_lut"] = f.design.best_match.validity_lut_in_bram ? "bram"
                        : f.design.best_match.census_storage == plen::CensusStorage::ddr ? "ddr"
                                                                                         : "with_census_codes";
    // The memory interface as the design resolves it (the knobs a file or --set may have changed).
    const plen::MemoryDesign& mem = f.design.memory;
    r["memory"] = {{"scan_order", plen::scan_order_name(f.design.scan)},
                   {"scan_order_auto", f.design.scan_auto},   // chosen by `scan_order: auto` for this frame
                   {"census_storage", plen::census_storage_name(f.design.best_match.census_storage)},
                   {"image_hp_ports", mem.image_hp_ports},
                   {"output_hp_port", mem.output_hp_port},
                   {"image_layout", plen::image_layout_name(mem.image_layout)},
                   // A stripe width means nothing for an image stored row by row: null, not the unused key.
                   {"block_columns", mem.image_layout == plen::ImageLayout::column_blocks ? nlohmann::json(mem.block_columns)
                                                                                           : nlohmann::json(nullptr)},
                   {"data_width_bytes", mem.data_width_bytes},
                   {"max_burst_beats", mem.max_burst_beats},
                   {"max_outstanding", mem.max_outstanding}};
    r["dsp48e2"] = dsp.total();
    r["dsp48e2_available"] = sys.dsp48e2_available;
    r["dsp48e2_stages"] = {{"lens_grid", dsp.lens_grid},
                           {"pixel_classify", dsp.pixel_classify},
                           {"census", dsp.census},
                           {"best_match", dsp.best_match},
                           {"depth_evaluation", dsp.depth}};
    const plen::StageSchedule& sch = f.schedule;
    r["schedule"] = {{"lens_loop", loop_json(sch.lens_loop)},
                     {"pixel_classify_loop", loop_json(sch.pixel_classify)},
                     {"census_loop", loop_json(sch.census)},
                     {"candidate_loop", loop_json(sch.candidate)},
                     {"target_loop", loop_json(sch.target)},
                     {"depth_loop", loop_json(sch.depth)},
                     {"hamming_cycles", sch.hamming_cycles},
                     {"candidate_trip", sch.candidate_trip},
                     {"candidates_per_target", sch.candidates_per_target},
                     // exit: the target loop runs the targets each search visits; predicated: all of the plan's
                     {"early_termination", plen::early_termination_name(design.best_match.early_termination)},
                     {"early_termination_flag", plen::flag_timing_name(design.best_match.early_termination_flag)},
                     {"plan_targets", f.plan.targets.size()},
                     // one reference pixel searching every target of the plan (the HLS-style estimate's)
                     {"worst_case_pixel_cycles",
                      plen::best_match_pixel_cycles(sch, plen::every_target_searched(f.plan.targets.size()))}};
    // A rolled candidate loop over DDR: an iteration with no candidate in the target costs this.
    if (sch.candidate_iterations_skip_outside)
        r["schedule"]["candidate_loop"]["skipped_iteration_cycles"] = sch.skipped_candidate_iteration_cycles;
    // A candidate loop (not unrolled into a pipelined target loop) runs over the target's span
    // (at most candidate_trip iterations) or all of them.
    if (!design.best_match.target_loop.pipelined)
        r["schedule"]["candidate_loop"]["trip_count"] = plen::candidate_trip_count_name(design.best_match.candidate_trip_count);
    // An overlapped target loop: targets started when the flag stops a search (their reads out, over
    // DDR), and whether the loop drains them or leaves at the stopping target's flag.
    if (sch.targets_in_flight_at_stop > 0) {
        r["schedule"]["target_loop"]["targets_in_flight_at_stop"] = sch.targets_in_flight_at_stop;
        r["schedule"]["target_loop"]["in_flight_targets_at_stop"] = sch.in_flight_targets_drained ? "drained" : "flushed";
    }
    // Census-buffer ports: accesses per target iteration (its targets side by side, each with its
    // candidates) over what the banks offer in II cycles.
    if (design.best_match.census_storage == plen::CensusStorage::bram && sch.target.pipelined) {
        const double ports = std::min<double>(static_cast<double>(sys.ops.bram_ports) * sch.census_buffer_banks, 1e9);   // bram.port_count a bank
        r["census_buffer_port_utilisation"] = static_cast<double>(sch.candidates_per_target) * sch.target_unroll /
                                              (ports * static_cast<double>(sch.target.ii.ii));
    }
    // HLS-style estimate (Table 3's "Max. Latency"): worst-case trip counts, every pixel valid and
    // searching every target, memories at the latency HLS schedules with, no contention. The
    // stages overlap through their streams, so the slowest stage plus the others' fill.
    {
        // The MLA geometry; before a simulation (plensim check) the pre-processing stage has not
        // computed it yet, so it is computed here the same way.
        MlaGeometry computed;
        if (f.geometry.lenses.empty()) computed = compute_mla_geometry(f.lattice, f.calibration, f.width, f.height);
        const MlaGeometry& geometry = f.geometry.lenses.empty() ? computed : f.geometry;
        const std::size_t lenses = geometry.lenses.size();
        const std::int64_t pixels = std::int64_t{f.width} * f.height;
        const PixelWork worst = plen::every_target_searched(f.plan.targets.size());
        const bool by_lens = design.best_match.census_storage == plen::CensusStorage::lens_buffer;
        const std::int64_t slices = f.slice_count(), length = f.slice_length();
        // The pixel loop's entry and exit, once a slice (once a lens with a per-lens buffer): facts §8.
        const std::int64_t pixel_loop_executions = by_lens ? static_cast<std::int64_t>(lenses) : slices;
        const std::int64_t worst_pixel_cycles = plen::best_match_pixel_cycles(sch, worst);
        std::int64_t best_match_latency = pixels * worst_pixel_cycles + pixel_loop_executions * sch.loop_entry_exit_cycles;
        // The search's pixel loop (BS1bc), which the target loop's variable trip count keeps rolled:
        // its longest iteration, and its entry and exit once a slice (a lens).
        r["schedule"]["best_match_pixel_loop"] = {{"pipelined", false},
                                                  {"depth_cycles", worst_pixel_cycles},
                                                  {"entry_exit_cycles", sch.loop_entry_exit_cycles},
                                                  {"executions", pixel_loop_executions},
                                                  {"executed_per", by_lens ? "lens" : "slice"}};
        // Each lens bursts in its micro-image and every target's before its search. The beats a row
        // touches depend on its address only modulo the beat: the census scratch is aligned
        // (ps_driver.h), so `plensim check`, before the driver has written census_addr, counts the same.
        if (by_lens)
            for (std::size_t l = 0; l < lenses; ++l)
                best_match_latency += plen::lens_fetch_scheduled_cycles(
                    plen::lens_fetch_runs(f, geometry, static_cast<int>(l), static_cast<int>(f.plan.targets.size())),
                    f.ops.maxi_assumed_latency_cycles, static_cast<unsigned>(design.memory.data_width_bytes));
        const std::int64_t stage_latency[4] = {
            sch.lens_loop.latency(static_cast<std::int64_t>(lenses)) + sch.pixel_classify.frame_latency(slices, length, sch.loop_entry_exit_cycles),
            sch.census.frame_latency(slices, length, sch.loop_entry_exit_cycles), best_match_latency,
            sch.depth.frame_latency(slices, length, sch.loop_entry_exit_cycles)};
        // The pre-processing stage runs the lens grid before its first pixel, so its fill holds both.
        const std::int64_t fill[4] = {sch.lens_loop.latency(static_cast<std::int64_t>(lenses)) + sch.pixel_classify.depth_cycles,
                                      sch.census.depth_cycles,
                                      worst_pixel_cycles, sch.depth.depth_cycles};
        // With a per-lens buffer the search starts once the census has written the whole frame, and
        // the depth stage once every lens is searched: those stages follow one another.
        const int streamed = by_lens ? 2 : 4;
        int slowest = 0;
        std::int64_t estimate = 0;
        for (int i = 0; i < streamed; ++i)
            if (stage_latency[i] > stage_latency[slowest]) slowest = i;
        for (int i = 0; i < streamed; ++i) estimate += i == slowest ? stage_latency[i] : fill[i];
        for (int i = streamed; i < 4; ++i) estimate += stage_latency[i];
        r["hls_estimate_cycles"] = estimate;
    }
}

}  // namespace

void check_keys_read(const config::Config& cfg, const frame_inputs& in, build_errors on_build_error) {
    if (on_build_error == build_errors::report) {   // every check of a run's elaboration, the fit to the device too
        (void)elaborate_checked(cfg, in);
        return;
    }
    std::unique_ptr<plen_system> top;
    plen::PlenDesign design;
    plen::OperatorLatencies ops;
    try {
        design = plen::plen_design_from_config(cfg);
        ops = plen::operator_latencies_from_config(cfg);
        top = std::make_unique<plen_system>("system", cfg, design, ops, in.calibration, in.image.width, in.image.height);
    } catch (const InputError&) {
        if (on_build_error == build_errors::report) throw;
        return;   // not built, so not every key was read: the run gives this error
    }
    cfg.check_all_used();
}

nlohmann::json describe_design(const config::Config& cfg, const frame_inputs& in) {
    const std::unique_ptr<elaborated_system> sys = elaborate_checked(cfg, in);
    nlohmann::json r;
    add_static_report(r, *sys, cfg, in);
    return r;
}

std::string functional_cache_staging_file(const config::Config& cfg, const frame_inputs& in) {
    if (in.functional_cache_dir.empty()) return "";
    try {
        const plen::PlenDesign design = plen::plen_design_from_config(cfg);
        return partial_output_path(functional_frame_path(in.functional_cache_dir, functional_key(in.image, in.calibration, design.algorithm)));
    } catch (const InputError&) {
        return "";   // the run refuses the design itself, before it could write the cache
    }
}

std::vector<std::string> partial_output_files(const std::string& vcd_path, const std::string& trace_tx_path) {
    std::vector<std::string> files;
    if (!vcd_path.empty()) files.push_back(partial_output_path(vcd_path) + ".vcd");   // SystemC appends ".vcd"
    if (!trace_tx_path.empty()) files.push_back(partial_output_path(trace_tx_path));
    return files;
}

frame_outputs run_frame(const config::Config& cfg, const frame_inputs& in, const std::string& vcd_path,
                        const std::string& trace_tx_path, std::uint64_t trace_tx_event_limit,
                        const trace::growth_warning& trace_tx_growth, const std::vector<std::string>& vcd_signals,
                        OutputFileSet* traces_into) {
    // The cache directory is made (or refused) before the simulation, not after minutes of it; one
    // this run made is removed again if the run fails before storing anything in it.
    struct remove_if_made_and_empty {
        std::string dir;
        ~remove_if_made_and_empty() {
            std::error_code ec;   // a destructor must not throw
            if (!dir.empty() && std::filesystem::is_empty(dir, ec)) std::filesystem::remove(dir, ec);
        }
    } made_cache_dir;
    if (!in.functional_cache_dir.empty()) {
        std::error_code ec;
        if (!std::filesystem::exists(in.functional_cache_dir, ec)) made_cache_dir.dir = in.functional_cache_dir;
        prepare_functional_cache_dir(in.functional_cache_dir);
    }
    const std::unique_ptr<elaborated_system> elaborated = elaborate_checked(cfg, in);
    const plen::PlenDesign& design = elaborated->design;
    plen_system& top = *elaborated->top;
    const unsigned available = elaborated->bram18k_available, dsp_available = elaborated->dsp48e2_available;
    const plen::DspUse& dsp = elaborated->dsp;
    sc_core::sc_report_handler::set_actions(sc_core::SC_INFO, sc_core::SC_DO_NOTHING);   // no kernel chatter on stdout
    // The transaction trace streams into a partial file that the recorder removes unless committed.
    std::unique_ptr<trace::tx_recorder> tx;
    if (!trace_tx_path.empty()) {
        tx = std::make_unique<trace::tx_recorder>(trace_tx_path, trace_tx_event_limit, trace_tx_growth);
        top.plen.record_transactions(tx.get());
        // Groups appear in this order: the Plen-Module, the HP ports, the DDR banks.
        for (sc_core::sc_object* child : top.platform.get_child_objects())
            if (auto* hp = dynamic_cast<platform::hp_port*>(child)) hp->record_transactions(tx.get());
        for (sc_core::sc_object* child : top.platform.get_child_objects())
            if (auto* ddr = dynamic_cast<platform::ddr4_controller*>(child)) ddr->record_transactions(tx.get());
    }
    // The VCD is written under a temporary name and renamed when the run has succeeded.
    sc_core::sc_trace_file* tf = nullptr;
    std::optional<trace::vcd_sink> vcd;
    std::string vcd_temp;
    struct remove_on_failure {
        std::string path;
        ~remove_on_failure() {
            std::error_code ec;   // a destructor must not throw
            if (!path.empty()) std::filesystem::remove(path, ec);
        }
    } partial_vcd;
    if (!vcd_path.empty()) {
        vcd_temp = partial_output_path(vcd_path);
        partial_vcd.path = partial_output_files(vcd_path, "").front();
        // SystemC opens the file only when the simulation starts, and reports a failure there as an
        // internal error; trying it here makes an unwritable path an input error like any other.
        std::fclose(open_partial_output(vcd_path, partial_vcd.path, "VCD file"));
        tf = sc_core::sc_create_vcd_trace_file(vcd_temp.c_str());   // SystemC appends ".vcd"
        tf->set_time_unit(1, sc_core::SC_PS);   // DDR commands fall on 0.9375 ns clock edges
        vcd.emplace(tf, vcd_signals);
        top.trace(&*vcd);
        vcd->check_every_pattern_matched();
    }
    std::optional<FunctionalFrame> cached;
    const std::uint64_t functional_key_value = functional_key(in.image, in.calibration, design.algorithm);
    if (!in.functional_cache_dir.empty())
        cached = load_functional_frame(in.functional_cache_dir, functional_key_value, in.image.width, in.image.height);
    if (cached) top.plen.use_functional_results(&*cached);
    top.load_image(in.image);
    const auto sim_start = std::chrono::steady_clock::now();
    sc_core::sc_start();
    const double simulation_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - sim_start).count();
    const std::string vcd_cut_short =
        vcd_path + ": the VCD file could not be written whole (the disk is full or the file size limit was reached)";
    if (tf) {
        sc_core::sc_close_vcd_trace_file(tf);
        if (!trace::append_vcd_end_time(partial_vcd.path, static_cast<std::uint64_t>(std::llround(
                                                              sc_core::sc_time_stamp() / sc_core::sc_time(1, sc_core::SC_PS)))))
            throw InputError(vcd_cut_short);
    }

    const ps_driver_result& drv = top.driver.result();
    if (!drv.completed) throw std::runtime_error("simulation ended before the accelerator interrupted the APU");
    // SystemC's writer does not report a failed write; a VCD cut short is no trace to hand over.
    if (tf && written_file_may_be_cut(partial_vcd.path)) throw InputError(vcd_cut_short);
    // Both finished: they appear when the caller commits its outputs, or now, both or neither.
    OutputFileSet own_traces;
    OutputFileSet& traces = traces_into ? *traces_into : own_traces;
    if (tx) traces.adopt(trace_tx_path, tx->finish_unnamed(sc_core::sc_time_stamp()));   // a write error throws first
    if (tf) traces.adopt(vcd_path, partial_vcd.path);
    partial_vcd.path.clear();   // the set's to remove or rename now
    if (!traces_into) own_traces.commit();
    const plen::frame_context& f = top.plen.frame();
    frame_outputs out;
    out.depth = top.read_depth_map();

    // Functional check against the golden model, bit for bit.
    const bool cached_was_used = cached.has_value();
    // The golden model's results: from the cache, or computed now (and stored for the next run).
    FunctionalFrame golden;
    if (cached) {
        golden = std::move(*cached);
    } else {
        GoldenResult g = run_golden_model(in.image, in.calibration, design.algorithm);
        golden = FunctionalFrame{std::move(g.census), std::move(g.matches), std::move(g.depth)};
        if (!in.functional_cache_dir.empty()) {
            // The cache only saves later runs time: a full disk or a lost directory costs them that
            // time, not this run its result.
            try {
                store_functional_frame(in.functional_cache_dir, functional_key_value, golden);
            } catch (const InputError& e) {
                std::fprintf(stderr, "plensim: warning: the functional cache was not written (%s); the run goes on without it\n",
                             e.what());
            }
        }
    }
    bool census_equal = golden.census == f.census, depth_equal = golden.depth.data.size() == out.depth.data.size();
    for (std::size_t p = 0; depth_equal && p < out.depth.data.size(); ++p)
        depth_equal = std::memcmp(&golden.depth.data[p], &out.depth.data[p], sizeof(float)) == 0;
    bool matches_equal = true;
    for (std::size_t p = 0; matches_equal && p < golden.matches.matches.data.size(); ++p) {
        const BestMatch &a = golden.matches.matches.data[p], &b = f.matches.matches.data[p];
        matches_equal = a.target == b.target && a.candidate == b.candidate && a.cost == b.cost &&
                        equal_work(golden.matches.work.data[p], f.matches.work.data[p]);
    }
    // The search takes its codes from the kernels; with the codes in DDR, every word the best-match
    // stage read back was checked against the one the census stage wrote there.
    const bool census_readback_equal = f.census_readback.words_differing == 0;
    out.golden_equal = census_equal && depth_equal && matches_equal && census_readback_equal;

    const zcu102_stats ps = top.platform.stats();
    const sc_core::sc_time active = f.last_write_done - f.started_at;
    const double active_s = active.to_seconds();
    const std::uint64_t active_cycles = f.cycles(active);
    nlohmann::json& r = out.report;
    r["plensim_sources"] = build::kModelSources;   // the code that computed this report
    r["algorithm"] = params_to_json(design.algorithm);   // what was computed (kernels/params.h)
    r["execution_cycles"] = drv.timer_cycles;
    // The AXI Timer's clock, which the cycles count: the PL's unless axi_timer.clock_mhz sets another.
    r["execution_cycles_clock_mhz"] = top.driver.params().timer_clock_mhz;
    r["execution_time_ms"] = drv.execution_time_ms;
    r["fps"] = drv.execution_time_ms > 0 ? 1000.0 / drv.execution_time_ms : 0.0;
    r["accelerator_cycles"] = active_cycles;
    r["simulation_wall_s"] = simulation_wall_s;   // sc_start only: the model's own speed
    r["functional_results"] = cached_was_used ? "cache" : "computed";
    add_static_report(r, *elaborated, cfg, in);
    const plen::StageSchedule& sch = f.schedule;
    r["stages"] = {{"preprocessing", stage_json(f.preprocessing_stats, f.clock)},
                   {"census", stage_json(f.census_stats, f.clock)},
                   {"best_match", stage_json(f.best_match_stats, f.clock)},
                   {"depth_evaluation", stage_json(f.depth_stats, f.clock)}};
    {
        // The bottleneck: the stage that spends the most of the frame computing or waiting for memory
        // data, never for its input or for room in its output (the others wait on it).
        const plen::stage_stats* bottleneck = &f.preprocessing_stats;
        for (const plen::stage_stats* st : {&f.census_stats, &f.best_match_stats, &f.depth_stats})
            if (st->busy_cycles + st->stall_cycles > bottleneck->busy_cycles + bottleneck->stall_cycles) bottleneck = st;
        const double frame = active_cycles > 0 ? static_cast<double>(active_cycles) : 1.0;
        r["bottleneck"] = {{"stage", bottleneck->name},
                           {"busy_fraction", static_cast<double>(bottleneck->busy_cycles) / frame},
                           {"stall_fraction", static_cast<double>(bottleneck->stall_cycles) / frame}};
    }
    if (f.schedule.candidate_trip_spans_target && !design.worst_case_trip_counts) {
        r["stages"]["best_match"]["candidate_loops_run"] = f.candidate_spans.loops_run;
        r["stages"]["best_match"]["candidate_iterations_run"] = f.candidate_spans.iterations_run;
    }
    const std::uint64_t hits = ps.ddr.row_hits, misses = ps.ddr.row_misses, conflicts = ps.ddr.row_conflicts;
    const double accesses = static_cast<double>(hits + misses + conflicts);
    const auto gb_per_accelerator_s = [&](std::uint64_t bytes) { return active_s > 0 ? static_cast<double>(bytes) / active_s / 1e9 : 0.0; };
    r["ddr"] = {{"bytes_read", ps.ddr.bytes_read},
                {"bytes_written", ps.ddr.bytes_written},
                {"burst_bytes_read", ps.ddr.burst_bytes_read},
                {"burst_bytes_written", ps.ddr.burst_bytes_written},
                {"reads", ps.ddr.reads},
                {"writes", ps.ddr.writes},
                // bytes the accelerator asked for, and what the DRAM moved for them (whole 64-byte
                // bursts: a 4-byte census read moves 64), over the accelerator's time
                {"bandwidth_gb_per_s", gb_per_accelerator_s(ps.ddr.bytes_read + ps.ddr.bytes_written)},
                {"burst_bandwidth_gb_per_s", gb_per_accelerator_s(ps.ddr.burst_bytes_read + ps.ddr.burst_bytes_written)},
                {"row_hits", hits},
                {"row_misses", misses},
                {"row_conflicts", conflicts},
                {"row_hit_rate", accesses > 0 ? static_cast<double>(hits) / accesses : 0.0},
                {"refresh_stalls", ps.ddr.refresh_stalls}};
    nlohmann::json hp = nlohmann::json::array();
    // The ports count their data beats in cycles of their own clock (hp_port.clock_mhz), which
    // need not be the accelerator's.
    const double hp_port_cycles = active_s * top.platform.params().hp_port.clock_mhz * 1e6;
    for (std::size_t n = 0; n < ps.hp.size(); ++n) {
        const platform::hp_port_stats& h = ps.hp[n];
        hp.push_back({{"name", "S_AXI_HP" + std::to_string(n) + "_FPD"},
                      {"read_transactions", h.read_transactions},
                      {"write_transactions", h.write_transactions},
                      {"ps_bursts", h.ps_bursts},
                      {"bytes_read", h.bytes_read},
                      {"bytes_written", h.bytes_written},
                      {"read_utilisation", hp_port_cycles > 0 ? static_cast<double>(h.read_busy_cycles) / hp_port_cycles : 0.0},
                      {"write_utilisation", hp_port_cycles > 0 ? static_cast<double>(h.write_busy_cycles) / hp_port_cycles : 0.0},
                      {"max_outstanding_reads", h.max_outstanding_reads},
                      {"max_outstanding_writes", h.max_outstanding_writes},
                      {"responses_held_for_order", h.responses_held_for_order},
                      {"order_hold_ns", h.order_hold_total.to_seconds() * 1e9}});
    }
    r["hp_ports"] = hp;
    r["transactions"] = {{"census_stage", f.census_stats.transactions},
                         {"best_match_stage", f.best_match_stats.transactions},
                         {"depth_stage", f.depth_stats.transactions},
                         {"apu_register_accesses", drv.register_accesses},
                         {"protocol_violations", ps.protocol_violations},
                         {"first_protocol_violation", ps.first_protocol_violation}};
    r["interrupt"] = {{"isr_before_clear", drv.isr_before_clear}, {"isr_after_clear", drv.isr_after_clear}};
    {   // the word the APU read back through the AXI BRAM controller, against the frame's data
        r["apu_result_read"] = {{"buffer", top.plen.result_bram_name()}, {"offset_bytes", top.driver_probe_offset()}, {"word", drv.result_word}};
        // Only the validity LUT holds data the model writes; the match channel is modelled for its
        // timing and capacity, so a word read from it has nothing to be compared with.
        if (const unsigned entry = top.plen.validity_lut_entry_bytes()) {
            std::uint32_t expected = 0;
            const std::uint64_t first = top.driver_probe_offset() / entry;
            for (unsigned e = 0; e < 4 / entry && first + e < f.geometry.valid.data.size(); ++e)
                expected |= static_cast<std::uint32_t>(plen::pixel_class(f.geometry, first + e)) << (8 * entry * e);
            r["apu_result_read"]["compared"] = true;
            r["apu_result_read"]["expected"] = expected;
            r["apu_result_read"]["equal"] = drv.result_word == expected;
        } else {
            r["apu_result_read"]["compared"] = false;
        }
    }
    // First-order power (facts §9): PS and device static power, plus dynamic energy per DDR bit,
    // per BRAM access and per busy stage-cycle, over the frame time.
    {
        const platform::platform_params& pp = top.platform.params();
        std::uint64_t present = 0;
        for (const PixelWork& w : f.matches.work.data) present += w.targets_present;
        const std::uint64_t pixels = static_cast<std::uint64_t>(f.width) * f.height;
        // First order, per pixel: the census line buffer's write and its w reads of the window
        // column, the match channel's write and read; the image stripe's write and read where it
        // has one. The codes on chip (circular buffer or lens buffer) count their reads only.
        std::uint64_t bram_accesses = pixels * static_cast<std::uint64_t>(f.design.algorithm.census_window + 1 + 2);
        for (const plen::plen_buffer& b : top.plen.buffers())
            if (b.name == "image_stripe_buffer") bram_accesses += 2 * pixels;   // the design has it (plen_buffers.cpp)
        // The codes on chip: each pixel's own word, and each present target's M candidate reads.
        if (f.design.best_match.census_storage != plen::CensusStorage::ddr)
            bram_accesses += present * static_cast<std::uint64_t>(sch.candidates_per_target) + pixels;
        if (f.design.best_match.validity_lut_in_bram) bram_accesses += pixels + present;
        const std::uint64_t busy = f.preprocessing_stats.busy_cycles + f.census_stats.busy_cycles +
                                   f.best_match_stats.busy_cycles + f.depth_stats.busy_cycles;
        const double frame_s = drv.execution_time_ms / 1e3;
        // The DRAM moves whole BL8 bursts: a 4-byte census read costs the 64 bytes of its burst
        // (facts §9 derives the energy per BL8).
        const double ddr_j = static_cast<double>(ps.ddr.burst_bytes_read + ps.ddr.burst_bytes_written) * 8.0 *
                             pp.power.ddr_energy_pj_per_bit * 1e-12;
        const double bram_j = static_cast<double>(bram_accesses) * pp.bram_device.energy_per_access_pj * 1e-12;
        const double pl_j = static_cast<double>(busy) * pp.power.pl_active_cycle_energy_pj * 1e-12;
        const double total_w = pp.power.ps_w + pp.power.device_static_w + (frame_s > 0 ? (ddr_j + bram_j + pl_j) / frame_s : 0.0);
        r["power"] = {{"total_w", total_w},
                      {"ps_w", pp.power.ps_w},
                      {"device_static_w", pp.power.device_static_w},
                      {"ddr_dynamic_w", frame_s > 0 ? ddr_j / frame_s : 0.0},
                      {"bram_dynamic_w", frame_s > 0 ? bram_j / frame_s : 0.0},
                      {"pl_dynamic_w", frame_s > 0 ? pl_j / frame_s : 0.0},
                      {"bram_accesses", bram_accesses},
                      {"busy_stage_cycles", busy},
                      {"fps_per_w", total_w > 0 && frame_s > 0 ? 1.0 / frame_s / total_w : 0.0}};
    }

    const DepthMetrics m = compute_metrics(out.depth, f.geometry.valid, in.truth ? &*in.truth : nullptr);
    r["depth"] = {{"metrics", metrics_to_json(m, in.truth.has_value())},
                  {"work", work_to_json(f.matches.work)},
                  {"golden_equal", out.golden_equal},
                  {"census_equal", census_equal},
                  {"census_readback", {{"words_checked", f.census_readback.words_checked},
                                       {"words_differing", f.census_readback.words_differing}}},
                  {"matches_equal", matches_equal},
                  {"depth_equal", depth_equal},
                  {"saturated_estimates", saturated_estimates(out.depth, design.algorithm)},
                  {"flat_window_estimates", flat_window_estimates(in.image, out.depth, design.algorithm.census_window)}};
    // Estimates that saturated although the static note (add_static_report) did not predict it: a
    // lens type's depth_max bounded the prediction, and this camera's matches went beyond it.
    if (const std::string saturation = unpredicted_saturation_warning(out.depth, f.plan, f.calibration, design.algorithm);
        !saturation.empty())
        r["design_notes"].push_back(fixed_point_note(cfg, saturation));

    std::ostringstream t;
    char line[256];
    std::snprintf(line, sizeof line, "design            %s\n", design.name.c_str());
    t << line;
    std::snprintf(line, sizeof line, "execution time    %.3f ms  (%llu cycles at %.6g MHz, AXI Timer)   %.1f fps\n",
                  drv.execution_time_ms, static_cast<unsigned long long>(drv.timer_cycles),
                  top.driver.params().timer_clock_mhz,   // the timer's clock, which need not be the PL's
                  r["fps"].get<double>());
    t << line;
    std::snprintf(line, sizeof line, "BRAM_18K          %llu of %u\n", static_cast<unsigned long long>(top.plen.bram18k()),
                  available);
    t << line;
    std::snprintf(line, sizeof line, "DSP48E2           %d of %u\n", dsp.total(), dsp_available);
    t << line;
    std::snprintf(line, sizeof line, "HLS-style estimate %lld cycles = %.3f ms (worst-case trips, fixed memory latency)\n",
                  static_cast<long long>(r["hls_estimate_cycles"].get<std::int64_t>()),
                  r["hls_estimate_cycles"].get<double>() / (design.clock_mhz * 1e3));
    t << line;
    std::snprintf(line, sizeof line, "power             %.2f W (first-order model), %.2f fps/W\n",
                  r["power"]["total_w"].get<double>(), r["power"]["fps_per_w"].get<double>());
    t << line;
    // The header in the columns' own widths, so that each name ends above its numbers.
    std::snprintf(line, sizeof line, "%-16s %10s %10s %10s %10s %12s %14s\n", "stage (cycles)", "busy", "stall", "blocked", "idle",
                  "achieved II", "transactions");
    t << line;
    for (const plen::stage_stats* s : {&f.preprocessing_stats, &f.census_stats, &f.best_match_stats, &f.depth_stats}) {
        std::snprintf(line, sizeof line, "%-16s %10llu %10llu %10llu %10llu %12.3f %14llu\n", s->name.c_str(),
                      static_cast<unsigned long long>(s->busy_cycles), static_cast<unsigned long long>(s->stall_cycles),
                      static_cast<unsigned long long>(s->blocked_cycles), static_cast<unsigned long long>(s->idle_cycles),
                      s->achieved_ii(),
                      static_cast<unsigned long long>(s->transactions));
        t << line;
    }
    {
        const nlohmann::json& b = r["bottleneck"];
        std::snprintf(line, sizeof line, "bottleneck        %s: busy %.1f %%, stalled on memory %.1f %% of the accelerator's %llu cycles\n",
                      b["stage"].get<std::string>().c_str(), 100.0 * b["busy_fraction"].get<double>(),
                      100.0 * b["stall_fraction"].get<double>(), static_cast<unsigned long long>(active_cycles));
        t << line;
    }
    t << schedule_table(r["schedule"]);
    std::snprintf(line, sizeof line, "DDR               %.2f MB read, %.2f MB written, %.3f GB/s, row-hit rate %.3f\n",
                  ps.ddr.bytes_read / 1e6, ps.ddr.bytes_written / 1e6, r["ddr"]["bandwidth_gb_per_s"].get<double>(),
                  r["ddr"]["row_hit_rate"].get<double>());
    t << line;
    for (const auto& h : hp) {
        if (h["read_transactions"].get<std::uint64_t>() + h["write_transactions"].get<std::uint64_t>() == 0) continue;
        std::snprintf(line, sizeof line, "%-17s %llu reads, %llu writes, R %.1f %%, W %.1f %% busy\n",
                      h["name"].get<std::string>().c_str(),
                      static_cast<unsigned long long>(h["read_transactions"].get<std::uint64_t>()),
                      static_cast<unsigned long long>(h["write_transactions"].get<std::uint64_t>()),
                      100.0 * h["read_utilisation"].get<double>(), 100.0 * h["write_utilisation"].get<double>());
        t << line;
    }
    if (ps.protocol_violations) {
        // A modelled transfer broke an AXI rule: the timing of such a run is not to be trusted.
        std::snprintf(line, sizeof line, "AXI protocol      %llu VIOLATIONS (report.json transactions.protocol_violations), the first: ",
                      static_cast<unsigned long long>(ps.protocol_violations));
        t << line << ps.first_protocol_violation << "\n";
    }
    std::snprintf(line, sizeof line, "depth             %zu estimates, density %.3f", m.valid_pixels, m.density);
    t << line;
    if (in.truth) t << ", " << accuracy_text(m);
    t << (out.golden_equal ? "; equal to the golden model\n" : "; DIFFERS from the golden model\n");
    out.table = t.str();
    return out;
}

}  // namespace plensim::system
