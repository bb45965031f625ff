#pragma once
// AXI4-Lite control interface of the Plen-Module in the HLS register map (UG1399 "Controlling
// Hardware"; facts §5): 0x00 CTRL (ap_start, ap_done clear-on-read, ap_idle, ap_ready),
// 0x04 GIE, 0x08 IER, 0x0C ISR (toggle on write), arguments from 0x10 at an 8-byte stride.
// ISR[0] (ap_done) and ISR[1] (ap_ready) latch their events only while IER enables them, as the
// generated s_axilite logic does; the interrupt output is the level GIE && (ISR[0] || ISR[1]),
// held until software toggles the ISR bit (facts §6).
#include <array>
#include <cstdint>
#include <deque>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_target_socket.h>

namespace plensim::plen {

namespace plen_reg {
inline constexpr std::uint64_t ctrl = 0x00, gie = 0x04, ier = 0x08, isr = 0x0C;
inline constexpr std::uint64_t image_addr = 0x10, depth_addr = 0x18, width = 0x20, height = 0x28, census_addr = 0x30;
inline constexpr std::uint64_t arg_stride = 0x08;                  // a 64-bit argument's data and reserved words
inline constexpr std::uint64_t map_end = census_addr + arg_stride;   // the bytes the slave's window must hold
inline constexpr std::uint32_t ap_start = 1u << 0, ap_done = 1u << 1, ap_idle = 1u << 2, ap_ready = 1u << 3;
}  // namespace plen_reg

struct plen_control_params {
    double clock_mhz = 200.0;
    unsigned access_latency_cycles = 2;   // slave handshake: hls.s_axilite_access_latency_cycles (calibrated, not in facts)
};

class plen_control : public sc_core::sc_module {
public:
    tlm_utils::simple_target_socket<plen_control> s_axi_control;   // from M_AXI_HPM0_FPD
    sc_core::sc_out<bool> interrupt;                               // to IRQ_F2P[n]
    sc_core::sc_out<bool> ap_start_out;                            // for traces
    sc_core::sc_out<bool> ap_done_out;

    plen_control(sc_core::sc_module_name name, plen_control_params params = {});

    // Accelerator side.
    const sc_core::sc_event& start_event() const { return start_event_; }
    void set_done();   // ap_done, ap_idle, ap_ready; raises the interrupt when enabled
    std::uint64_t argument(std::uint64_t offset) const;

private:
    void b_transport(tlm::tlm_generic_payload& gp, sc_core::sc_time& delay);
    void update_interrupt(const sc_core::sc_time& when = sc_core::SC_ZERO_TIME);
    void drive_outputs();
    // A write takes effect when it reaches the registers, not when the CPU called: posted writes
    // are called ahead of their arrival (axi_interconnect), and a read sees those that arrived
    // before it.
    struct pending_write {
        sc_core::sc_time at;
        std::uint64_t offset;
        std::uint32_t value;
    };
    void apply_arrived(const sc_core::sc_time& until);
    void apply_write(const pending_write& w);
    void on_arrival();

    plen_control_params p_;
    sc_core::sc_time cycle_;
    bool started_ = false, done_ = false, idle_ = true, ready_ = false;
    std::uint32_t gie_ = 0, ier_ = 0, isr_ = 0;
    std::array<std::uint32_t, 16> args_{};
    std::deque<pending_write> pending_;   // by arrival
    sc_core::sc_event start_event_;
    sc_core::sc_event_queue outputs_changed_;   // every arrival and output change, each at its own time
};

}  // namespace plensim::plen
