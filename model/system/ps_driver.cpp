#include "model/system/ps_driver.h"

#include "model/plen/plen_control.h"
#include "model/platform/axi_timer.h"
#include "tlm/axi_extension.h"

namespace plensim::system {

frame_buffer_layout lay_out_frame_buffers(std::uint64_t image_addr, std::uint64_t alignment_bytes, std::uint64_t pixels,
                                          unsigned census_code_bytes) {
    const auto after = [alignment_bytes](std::uint64_t base, std::uint64_t bytes) {
        return base + (bytes + alignment_bytes - 1) / alignment_bytes * alignment_bytes;
    };
    frame_buffer_layout b;
    b.image_addr = image_addr;
    b.depth_addr = after(b.image_addr, pixels);
    b.census_scratch_addr = after(b.depth_addr, pixels * sizeof(float));
    b.end_addr = b.census_scratch_addr + pixels * census_code_bytes;
    return b;
}

ps_driver::ps_driver(sc_core::sc_module_name name, ps_driver_params params, platform::gic& gic, bus m_axi_hpm0)
    : sc_module(name), p_(params), gic_(gic), m_axi_hpm0_(std::move(m_axi_hpm0)) {
    SC_HAS_PROCESS(ps_driver);
    SC_THREAD(run);
}

void ps_driver::access32(tlm::tlm_command command, std::uint64_t addr, std::uint32_t& value) {
    tlm::tlm_generic_payload gp;
    gp.set_command(command);
    gp.set_address(addr);
    gp.set_data_ptr(reinterpret_cast<unsigned char*>(&value));
    gp.set_data_length(4);
    gp.set_streaming_width(4);
    gp.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
    axi::attach_axi(gp, axi::make_lite());
    sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
    m_axi_hpm0_(gp, delay);
    if (gp.get_response_status() != tlm::TLM_OK_RESPONSE) SC_REPORT_ERROR("ps_driver", "AXI-Lite access failed");
    // Device memory: the CPU waits for a read's data, and for a write only until the interface has
    // taken it (posted; the interconnect keeps the accesses to a slave in program order).
    sc_core::wait(delay);
    ++result_.register_accesses;
}

std::uint64_t read_cascaded_count(const std::function<std::uint32_t(std::uint64_t)>& read32, std::uint64_t timer_base_addr) {
    namespace tmr = platform::axi_timer_reg;
    const std::uint32_t low = read32(timer_base_addr + tmr::tcr0);
    std::uint32_t high = read32(timer_base_addr + tmr::tcr1);
    if (read32(timer_base_addr + tmr::tcr0) < low) high = read32(timer_base_addr + tmr::tcr1) - 1u;
    return (std::uint64_t{high} << 32) | low;
}

std::uint32_t ps_driver::read32(std::uint64_t addr) {
    std::uint32_t value = 0;
    access32(tlm::TLM_READ_COMMAND, addr, value);
    return value;
}

void ps_driver::write32(std::uint64_t addr, std::uint32_t value) { access32(tlm::TLM_WRITE_COMMAND, addr, value); }

void ps_driver::run() {
    namespace reg = plen::plen_reg;
    namespace tmr = platform::axi_timer_reg;
    const std::uint64_t plen = p_.plen_control_base_addr, timer = p_.timer_base_addr;
    // Arguments: one 64-bit argument per 8-byte slot (UG1399), written as two 32-bit words.
    auto write_arg = [&](std::uint64_t offset, std::uint64_t value) {
        write32(plen + offset, static_cast<std::uint32_t>(value));
        write32(plen + offset + 4, static_cast<std::uint32_t>(value >> 32));
    };
    write_arg(reg::image_addr, p_.image_addr);
    write_arg(reg::depth_addr, p_.depth_addr);
    write_arg(reg::census_addr, p_.census_scratch_addr);
    write_arg(reg::width, p_.width);
    write_arg(reg::height, p_.height);
    write32(plen + reg::gie, 1);
    write32(plen + reg::ier, 1);   // ap_done interrupt
    const unsigned irq_id = platform::gic::id_of_f2p(p_.irq_f2p_line);
    gic_.enable(irq_id);

    // Timers 0 and 1 cascaded into one 64-bit up-counter (PG079 cascade mode), loaded with 0 and
    // started just before the accelerator: 32 bits would wrap after 2^32 cycles (21.5 s at 200 MHz),
    // less than the slowest Table 3 designs take with worst-case trip counts.
    write32(timer + tmr::tlr0, 0);
    write32(timer + tmr::tlr1, 0);
    write32(timer + tmr::tcsr0, tmr::casc | tmr::load);
    write32(timer + tmr::tcsr0, tmr::casc | tmr::ent);
    write32(plen + reg::ctrl, reg::ap_start);

    // Sleep (WFI) until the GIC raises the PL interrupt, then the ISR runs.
    while (gic_.acknowledge() != irq_id) sc_core::wait(gic_.irq_event());
    result_.interrupt_seen_at = sc_core::sc_time_stamp();
    const std::uint64_t count = read_cascaded_count([this](std::uint64_t a) { return read32(a); }, timer);
    result_.isr_before_clear = read32(plen + reg::isr);
    write32(plen + reg::isr, result_.isr_before_clear & 1u);   // toggle-on-write clears ap_done status
    result_.isr_after_clear = read32(plen + reg::isr);
    result_.ctrl_after_done = read32(plen + reg::ctrl);
    gic_.end_of_interrupt(irq_id);
    write32(timer + tmr::tcsr0, tmr::casc);   // stop
    // Intermediate results held in BRAM are read through the AXI BRAM controller (Section 6).
    result_.result_word = read32(p_.bram_controller_base_addr + p_.result_probe_offset_bytes);

    result_.timer_cycles = count;
    result_.execution_time_ms = static_cast<double>(count) / (p_.timer_clock_mhz * 1e3);
    result_.completed = true;

}

}  // namespace plensim::system
