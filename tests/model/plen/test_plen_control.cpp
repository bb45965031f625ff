// Register map of the Plen-Module's AXI4-Lite control slave (UG1399 "Controlling Hardware").
#include <catch2/catch.hpp>

#include <cstring>
#include <initializer_list>
#include <utility>

#include <systemc>
#include <tlm_utils/simple_initiator_socket.h>

#include "model/plen/plen_control.h"

using namespace plensim::plen;

namespace {

struct host : sc_core::sc_module {
    tlm_utils::simple_initiator_socket<host> socket{"socket"};
    explicit host(sc_core::sc_module_name n) : sc_module(n) {}
    std::uint32_t access(bool write, std::uint64_t addr, std::uint32_t value, sc_core::sc_time& delay,
                         tlm::tlm_response_status* status = nullptr) {
        tlm::tlm_generic_payload gp;
        gp.set_command(write ? tlm::TLM_WRITE_COMMAND : tlm::TLM_READ_COMMAND);
        gp.set_address(addr);
        gp.set_data_ptr(reinterpret_cast<unsigned char*>(&value));
        gp.set_data_length(4);
        gp.set_streaming_width(4);
        gp.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
        socket->b_transport(gp, delay);
        if (status) *status = gp.get_response_status();
        return value;
    }
};

struct bench {
    host cpu{"cpu"};
    plen_control ctl{"ctl"};
    sc_core::sc_signal<bool> irq{"irq"}, start{"start"}, done{"done"};
    bench() {
        cpu.socket.bind(ctl.s_axi_control);
        ctl.interrupt(irq);
        ctl.ap_start_out(start);
        ctl.ap_done_out(done);
    }
};

// CPU writes to the registers, then time for them to arrive: a write takes effect when it reaches
// the registers (posted writes are called ahead of that).
void write_registers(bench& b, std::initializer_list<std::pair<std::uint64_t, std::uint32_t>> writes) {
    sc_core::sc_time d;
    for (const auto& [offset, value] : writes) b.cpu.access(true, offset, value, d);
    sc_core::sc_start(sc_core::sc_time(100, sc_core::SC_NS));
}

}  // namespace

TEST_CASE("After reset CTRL reads ap_idle only", "[plen_control]") {
    bench b;
    sc_core::sc_start(sc_core::SC_ZERO_TIME);
    sc_core::sc_time d;
    CHECK(b.cpu.access(false, plen_reg::ctrl, 0, d) == plen_reg::ap_idle);
}

TEST_CASE("Writing ap_start raises the start event and CTRL reads ap_start", "[plen_control]") {
    bench b;
    bool started = false;
    sc_core::sc_spawn([&] {
        sc_core::wait(b.ctl.start_event());
        started = true;
    });
    sc_core::sc_start(sc_core::SC_ZERO_TIME);
    sc_core::sc_time d;
    b.cpu.access(true, plen_reg::ctrl, plen_reg::ap_start, d);
    sc_core::sc_start(sc_core::sc_time(1, sc_core::SC_US));
    CHECK(started);
    sc_core::sc_time d2;
    CHECK((b.cpu.access(false, plen_reg::ctrl, 0, d2) & plen_reg::ap_start) != 0);
}

TEST_CASE("ap_done raises the interrupt only with GIE and IER set, and ISR toggle clears it", "[plen_control]") {
    bench b;
    sc_core::sc_start(sc_core::SC_ZERO_TIME);
    write_registers(b, {{plen_reg::gie, 1}, {plen_reg::ier, 1}});
    sc_core::sc_time d;
    b.ctl.set_done();
    sc_core::sc_start(sc_core::sc_time(100, sc_core::SC_NS));
    CHECK(b.irq.read());
    CHECK(b.cpu.access(false, plen_reg::isr, 0, d) == 1u);
    b.cpu.access(true, plen_reg::isr, 1, d);   // toggle on write
    sc_core::sc_start(sc_core::sc_time(100, sc_core::SC_NS));
    CHECK_FALSE(b.irq.read());
    CHECK(b.cpu.access(false, plen_reg::isr, 0, d) == 0u);
}

TEST_CASE("Without GIE a finished frame does not interrupt", "[plen_control]") {
    bench b;
    sc_core::sc_start(sc_core::SC_ZERO_TIME);
    write_registers(b, {{plen_reg::ier, 1}});
    b.ctl.set_done();
    sc_core::sc_start(sc_core::sc_time(100, sc_core::SC_NS));
    CHECK_FALSE(b.irq.read());
}

TEST_CASE("Without IER a finished frame does not interrupt, even with GIE set", "[plen_control]") {
    bench b;
    sc_core::sc_start(sc_core::SC_ZERO_TIME);
    write_registers(b, {{plen_reg::gie, 1}});
    b.ctl.set_done();
    sc_core::sc_start(sc_core::sc_time(100, sc_core::SC_NS));
    CHECK_FALSE(b.irq.read());
}

TEST_CASE("ISR latches ap_done only while IER enables it: a later IER does not raise a past done", "[plen_control]") {
    bench b;
    sc_core::sc_start(sc_core::SC_ZERO_TIME);
    write_registers(b, {{plen_reg::gie, 1}});
    sc_core::sc_time d;
    b.ctl.set_done();   // IER 0: the done event is not latched
    CHECK(b.cpu.access(false, plen_reg::isr, 0, d) == 0u);
    b.cpu.access(true, plen_reg::ier, 1, d);
    sc_core::sc_start(sc_core::sc_time(100, sc_core::SC_NS));
    CHECK_FALSE(b.irq.read());
}

TEST_CASE("A latched ap_done keeps the interrupt up when IER is cleared, until ISR is toggled", "[plen_control]") {
    bench b;
    sc_core::sc_start(sc_core::SC_ZERO_TIME);
    write_registers(b, {{plen_reg::gie, 1}, {plen_reg::ier, 1}});
    sc_core::sc_time d;
    b.ctl.set_done();
    b.cpu.access(true, plen_reg::ier, 0, d);
    sc_core::sc_start(sc_core::sc_time(100, sc_core::SC_NS));
    CHECK(b.irq.read());
    b.cpu.access(true, plen_reg::isr, 1, d);
    sc_core::sc_start(sc_core::sc_time(100, sc_core::SC_NS));
    CHECK_FALSE(b.irq.read());
}

TEST_CASE("With IER[1] the ready event sets ISR[1] and interrupts", "[plen_control]") {
    bench b;
    sc_core::sc_start(sc_core::SC_ZERO_TIME);
    write_registers(b, {{plen_reg::gie, 1}, {plen_reg::ier, 2}});
    sc_core::sc_time d;
    b.ctl.set_done();   // not pipelined: ready with done
    sc_core::sc_start(sc_core::sc_time(100, sc_core::SC_NS));
    CHECK(b.cpu.access(false, plen_reg::isr, 0, d) == 2u);
    CHECK(b.irq.read());
}

TEST_CASE("ap_done is clear on read", "[plen_control]") {
    bench b;
    sc_core::sc_start(sc_core::SC_ZERO_TIME);
    b.ctl.set_done();
    sc_core::sc_time d;
    CHECK((b.cpu.access(false, plen_reg::ctrl, 0, d) & plen_reg::ap_done) != 0);
    CHECK((b.cpu.access(false, plen_reg::ctrl, 0, d) & plen_reg::ap_done) == 0);
}

TEST_CASE("Arguments are 64-bit at an 8-byte stride from 0x10", "[plen_control]") {
    bench b;
    sc_core::sc_start(sc_core::SC_ZERO_TIME);
    write_registers(b, {{plen_reg::depth_addr, 0x89ABCDEFu}, {plen_reg::depth_addr + 4, 0x1u}});
    CHECK(b.ctl.argument(plen_reg::depth_addr) == 0x189ABCDEFull);
}

TEST_CASE("Register access costs the slave's handshake cycles: 2 x 5 ns", "[plen_control]") {
    bench b;
    sc_core::sc_start(sc_core::SC_ZERO_TIME);
    sc_core::sc_time d = sc_core::SC_ZERO_TIME;
    b.cpu.access(false, plen_reg::ctrl, 0, d);
    CHECK(d == sc_core::sc_time(10, sc_core::SC_NS));
}

TEST_CASE("A 64-bit access is not AXI4-Lite and gets an error response", "[plen_control]") {
    bench b;
    sc_core::sc_start(sc_core::SC_ZERO_TIME);
    std::uint64_t wide = 0;
    tlm::tlm_generic_payload gp;
    gp.set_command(tlm::TLM_READ_COMMAND);
    gp.set_address(0);
    gp.set_data_ptr(reinterpret_cast<unsigned char*>(&wide));
    gp.set_data_length(8);
    gp.set_streaming_width(8);
    sc_core::sc_time d;
    b.cpu.socket->b_transport(gp, d);
    CHECK(gp.get_response_status() == tlm::TLM_BURST_ERROR_RESPONSE);
}

TEST_CASE("A posted write takes effect when it reaches the registers: a read arriving before it does not see it", "[plen_control]") {
    bench b;
    sc_core::sc_start(sc_core::SC_ZERO_TIME);
    sc_core::sc_time write_at(500, sc_core::SC_NS), early(100, sc_core::SC_NS), late(600, sc_core::SC_NS);
    b.cpu.access(true, plen_reg::ier, 1, write_at);   // called now, arrives at 500 ns
    CHECK(b.cpu.access(false, plen_reg::ier, 0, early) == 0u);
    CHECK(b.cpu.access(false, plen_reg::ier, 0, late) == 1u);
}

TEST_CASE("ap_start written ahead starts the accelerator when the write arrives, not when it was called", "[plen_control]") {
    bench b;
    sc_core::sc_time started_at = sc_core::SC_ZERO_TIME;
    sc_core::sc_spawn([&] {
        sc_core::wait(b.ctl.start_event());
        started_at = sc_core::sc_time_stamp();
    });
    sc_core::sc_start(sc_core::SC_ZERO_TIME);
    sc_core::sc_time d(300, sc_core::SC_NS);
    b.cpu.access(true, plen_reg::ctrl, plen_reg::ap_start, d);
    sc_core::sc_start(sc_core::sc_time(1, sc_core::SC_US));
    // sampled on the 300 ns edge, then the slave's 2 cycles of 5 ns (the test above)
    CHECK(started_at == sc_core::sc_time(310, sc_core::SC_NS));
    CHECK(b.start.read());
}

TEST_CASE("A CTRL write with byte enables is refused and does not start the accelerator", "[plen_control][tlm]") {
    // The TLM-2.0 base protocol (IEEE 1666-2011 §14.17): a target without byte-enable support
    // answers TLM_BYTE_ENABLE_ERROR_RESPONSE and carries out nothing (tlm/base_protocol.h).
    bench b;
    sc_core::sc_start(sc_core::SC_ZERO_TIME);
    std::uint32_t value = plen_reg::ap_start;
    unsigned char enables[4] = {0xff, 0xff, 0xff, 0xff};
    tlm::tlm_generic_payload gp;
    gp.set_command(tlm::TLM_WRITE_COMMAND);
    gp.set_address(plen_reg::ctrl);
    gp.set_data_ptr(reinterpret_cast<unsigned char*>(&value));
    gp.set_data_length(4);
    gp.set_streaming_width(4);
    gp.set_byte_enable_ptr(enables);
    gp.set_byte_enable_length(4);
    gp.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
    sc_core::sc_time d;
    b.cpu.socket->b_transport(gp, d);
    sc_core::sc_start(sc_core::sc_time(100, sc_core::SC_NS));
    CHECK(gp.get_response_status() == tlm::TLM_BYTE_ENABLE_ERROR_RESPONSE);
    CHECK_FALSE(b.start.read());
    sc_core::sc_time r;
    CHECK(b.cpu.access(false, plen_reg::ctrl, 0, r) == plen_reg::ap_idle);   // still idle, as after reset
}
