#pragma once
// The APU running the paper's bare-metal driver (Section 6) as a sequence of bus accesses over
// M_AXI_HPM0_FPD: program the Plen-Module's argument registers, enable its interrupt, reset and
// start the AXI Timer, set ap_start, sleep until the GIC signals the PL interrupt, acknowledge and
// clear it, and read the timer. The execution time reported is what this timer measured.
#include <cstdint>
#include <functional>

#include <systemc>
#include <tlm>

#include "model/platform/gic.h"

namespace plensim::system {

// The 64-bit count of a cascaded, running AXI Timer (PG079) through 32-bit reads: the low word
// first (the moment measured), then the high word; if the low word has wrapped by a second read, the
// carry came after the first, so the high word read after the wrap is one ahead.
std::uint64_t read_cascaded_count(const std::function<std::uint32_t(std::uint64_t)>& read32, std::uint64_t timer_base_addr);

// Where the driver puts a frame's buffers in PS DDR: the raw image (1 byte per pixel), the depth
// map (float32) and the census scratch (one code per pixel) one after another from `image_addr`,
// each on an `alignment_bytes` boundary (the platform's ps_driver section). With the platform's
// 0x10000000 and 16 MiB, frames up to 2048 x 2048 get 0x10/0x11/0x12 x 2^24; a larger frame moves
// the later buffers up, so no buffer overlaps another.
struct frame_buffer_layout {
    std::uint64_t image_addr = 0;
    std::uint64_t depth_addr = 0;
    std::uint64_t census_scratch_addr = 0;
    std::uint64_t end_addr = 0;   // one past the census scratch
};
frame_buffer_layout lay_out_frame_buffers(std::uint64_t image_addr, std::uint64_t alignment_bytes, std::uint64_t pixels,
                                          unsigned census_code_bytes);

struct ps_driver_params {
    std::uint64_t timer_base_addr = 0xA0000000;     // AXI Timer on the HPM0 map
    std::uint64_t plen_control_base_addr = 0xA0010000;
    std::uint64_t bram_controller_base_addr = 0xA0080000;   // AXI BRAM controller on the result buffer
    std::uint64_t result_probe_offset_bytes = 0;             // word the driver reads back after the frame
    // Frame buffers in PS DDR from image_addr; the other two from lay_out_frame_buffers for the frame.
    std::uint64_t image_addr = 0;                   // platform ps_driver.frame_buffers_base_bytes
    std::uint64_t depth_addr = 0;
    std::uint64_t census_scratch_addr = 0;
    unsigned irq_f2p_line = 0;                      // IRQ_F2P[n] the Plen-Module drives
    std::uint32_t width = 0;
    std::uint32_t height = 0;
    double timer_clock_mhz = 200.0;
};

struct ps_driver_result {
    bool completed = false;
    std::uint64_t timer_cycles = 0;                 // AXI Timer count from start to the read in the ISR path
    double execution_time_ms = 0.0;
    std::uint32_t isr_before_clear = 0;
    std::uint32_t isr_after_clear = 0;
    std::uint32_t ctrl_after_done = 0;
    std::uint32_t result_word = 0;                  // read through the AXI BRAM controller after the frame
    sc_core::sc_time interrupt_seen_at = sc_core::SC_ZERO_TIME;
    std::uint64_t register_accesses = 0;
};

class ps_driver : public sc_core::sc_module {
public:
    // The APU's master port into the PS interconnect (the platform's `apu` socket, M_AXI_HPM0_FPD side).
    using bus = std::function<void(tlm::tlm_generic_payload&, sc_core::sc_time&)>;

    ps_driver(sc_core::sc_module_name name, ps_driver_params params, platform::gic& gic, bus m_axi_hpm0);
    const ps_driver_result& result() const { return result_; }
    const ps_driver_params& params() const { return p_; }

private:
    void run();
    void access32(tlm::tlm_command command, std::uint64_t addr, std::uint32_t& value);
    std::uint32_t read32(std::uint64_t addr);
    void write32(std::uint64_t addr, std::uint32_t value);

    ps_driver_params p_;
    platform::gic& gic_;
    bus m_axi_hpm0_;
    ps_driver_result result_;
};

}  // namespace plensim::system
