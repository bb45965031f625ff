#include "model/plen/plen_control.h"

#include <algorithm>
#include <cstring>

#include "tlm/base_protocol.h"
#include "tlm/clock_edge.h"

namespace plensim::plen {

plen_control::plen_control(sc_core::sc_module_name name, plen_control_params params)
    : sc_module(name), s_axi_control("s_axi_control"), interrupt("interrupt"), ap_start_out("ap_start"),
      ap_done_out("ap_done"), p_(params), cycle_(1.0 / p_.clock_mhz, sc_core::SC_US) {
    s_axi_control.register_b_transport(this, &plen_control::b_transport);
    SC_HAS_PROCESS(plen_control);
    SC_METHOD(on_arrival);
    sensitive << outputs_changed_;
    dont_initialize();
}

void plen_control::on_arrival() {
    apply_arrived(sc_core::sc_time_stamp());
    drive_outputs();
}

void plen_control::apply_arrived(const sc_core::sc_time& until) {
    while (!pending_.empty() && pending_.front().at <= until) {
        const pending_write w = pending_.front();
        pending_.pop_front();
        apply_write(w);
    }
}

void plen_control::drive_outputs() {
    interrupt.write(gie_ && (isr_ & 3u) != 0);   // held by ISR, whatever IER is now
    ap_start_out.write(started_);
    ap_done_out.write(done_);
}

void plen_control::update_interrupt(const sc_core::sc_time& when) { outputs_changed_.notify(when); }

void plen_control::set_done() {
    apply_arrived(sc_core::sc_time_stamp());   // the writes that arrived by now, their method not yet run
    started_ = false;
    done_ = idle_ = ready_ = true;
    // ISR latches an event only while IER enables it (bit 0 ap_done, bit 1 ap_ready: a top
    // function that is not pipelined is ready for new inputs when it is done).
    isr_ |= ier_ & 3u;
    update_interrupt();
}

void plen_control::apply_write(const pending_write& w) {
    const sc_core::sc_time now = sc_core::sc_time_stamp();
    switch (w.offset) {
        case plen_reg::ctrl:
            if ((w.value & plen_reg::ap_start) && !started_) {
                started_ = true;
                idle_ = done_ = ready_ = false;
                start_event_.notify(w.at > now ? w.at - now : sc_core::SC_ZERO_TIME);   // the accelerator starts when the write lands
            }
            break;
        case plen_reg::gie: gie_ = w.value & 1u; break;
        case plen_reg::ier: ier_ = w.value & 3u; break;
        case plen_reg::isr: isr_ ^= (w.value & 3u); break;   // toggle on write
        default:
            if (w.offset >= plen_reg::image_addr) args_[(w.offset - plen_reg::image_addr) / 4] = w.value;
    }
}

std::uint64_t plen_control::argument(std::uint64_t offset) const {
    const std::size_t i = static_cast<std::size_t>((offset - plen_reg::image_addr) / 4);
    return std::uint64_t{args_[i]} | (std::uint64_t{args_[i + 1]} << 32);
}

void plen_control::b_transport(tlm::tlm_generic_payload& gp, sc_core::sc_time& delay) {
    // The slave samples the access on its clock's next edge (a PS-side clock may deliver it
    // between PL edges), then answers after its handshake.
    const sc_core::sc_time now = sc_core::sc_time_stamp();
    const sc_core::sc_time arrival = now + delay;
    const sc_core::sc_time sampled = axi::edge_at_or_after(arrival, cycle_);
    delay = (sampled > now ? sampled - now : sc_core::SC_ZERO_TIME) + cycle_ * static_cast<double>(p_.access_latency_cycles);
    if (axi::refuse_unsupported_attributes(gp)) return;   // a register is written whole
    if (gp.get_data_length() != 4 || (gp.get_address() & 3u) != 0) {
        gp.set_response_status(tlm::TLM_BURST_ERROR_RESPONSE);   // AXI4-Lite: one aligned 32-bit beat
        return;
    }
    const std::uint64_t a = gp.get_address();
    std::uint32_t value = 0;
    if (gp.is_write()) std::memcpy(&value, gp.get_data_ptr(), 4);
    if (a >= 0x40) {
        gp.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
        return;
    }
    if (gp.is_read()) {
        apply_arrived(now + delay);   // the writes that reached the registers before this read
        switch (a) {
            case plen_reg::ctrl:
                value = (started_ ? plen_reg::ap_start : 0u) | (done_ ? plen_reg::ap_done : 0u) |
                        (idle_ ? plen_reg::ap_idle : 0u) | (ready_ ? plen_reg::ap_ready : 0u);
                done_ = false;   // ap_done is clear on read
                update_interrupt(delay);
                break;
            case plen_reg::gie: value = gie_; break;
            case plen_reg::ier: value = ier_; break;
            case plen_reg::isr: value = isr_; break;
            default: value = a >= plen_reg::image_addr ? args_[(a - plen_reg::image_addr) / 4] : 0u;
        }
        std::memcpy(gp.get_data_ptr(), &value, 4);
    } else {
        const pending_write w{now + delay, a, value};
        pending_.insert(std::upper_bound(pending_.begin(), pending_.end(), w.at,
                                         [](const sc_core::sc_time& t, const pending_write& p) { return t < p.at; }),
                        w);
        update_interrupt(delay);   // applied then, by on_arrival
    }
    gp.set_response_status(tlm::TLM_OK_RESPONSE);
}

}  // namespace plensim::plen
