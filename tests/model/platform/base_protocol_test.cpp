// tlm/base_protocol.h: the slaves refuse byte enables and streaming bursts, as the TLM-2.0 base
// protocol asks of a target that does not support them (IEEE 1666-2011 §14.17), and carry out none
// of the refused transfer.
#include <catch2/catch.hpp>

#include <array>
#include <vector>

#include "model/platform/axi_bram_controller.h"
#include "model/platform/axi_interconnect.h"
#include "model/platform/axi_timer.h"
#include "model/platform/bram_array.h"
#include "model/platform/ddr4_controller.h"
#include "model/platform/hp_port.h"
#include "platform_test_util.h"
#include "tlm/base_protocol.h"

using namespace plensim;

namespace {

// A write of `data` at `addr`; with `byte_enables` (one per byte, 0xff = written) a masked write,
// with `streaming_width` below the length a streaming burst.
tlm::tlm_response_status write_with(test::test_initiator& self, std::uint64_t addr, std::vector<std::uint8_t> data,
                                    std::vector<std::uint8_t> byte_enables, unsigned streaming_width = 0) {
    tlm::tlm_generic_payload gp;
    gp.set_command(tlm::TLM_WRITE_COMMAND);
    gp.set_address(addr);
    gp.set_data_ptr(data.data());
    gp.set_data_length(static_cast<unsigned>(data.size()));
    gp.set_streaming_width(streaming_width ? streaming_width : static_cast<unsigned>(data.size()));
    if (!byte_enables.empty()) {
        gp.set_byte_enable_ptr(byte_enables.data());
        gp.set_byte_enable_length(static_cast<unsigned>(byte_enables.size()));
    }
    const auto ext = axi::make_incr(static_cast<unsigned>(data.size()), static_cast<unsigned>(std::min<std::size_t>(data.size(), 16)));
    axi::attach_axi(gp, ext);
    gp.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
    sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
    self.socket->b_transport(gp, delay);
    return gp.get_response_status();
}

const std::vector<std::uint8_t> kSixteenOnes(16, 0x11);
// Only the first four bytes enabled: a WSTRB of 0x000f on a 16-byte beat.
const std::vector<std::uint8_t> kFirstWordEnabled = {0xff, 0xff, 0xff, 0xff, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};

}  // namespace

TEST_CASE("A payload with byte enables or a streaming width below its length is refused, a plain one is not", "[platform][tlm]") {
    std::vector<std::uint8_t> data(8, 0), enables(8, 0xff);
    tlm::tlm_generic_payload gp;
    gp.set_data_ptr(data.data());
    gp.set_data_length(8);
    gp.set_streaming_width(8);
    gp.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
    CHECK_FALSE(axi::refuse_unsupported_attributes(gp));
    CHECK(gp.get_response_status() == tlm::TLM_INCOMPLETE_RESPONSE);   // left for the target to answer
    gp.set_streaming_width(4);                                           // one 4-byte location, twice
    CHECK(axi::refuse_unsupported_attributes(gp));
    CHECK(gp.get_response_status() == tlm::TLM_BURST_ERROR_RESPONSE);
    gp.set_streaming_width(8);
    gp.set_byte_enable_ptr(enables.data());   // even all bytes enabled: the target does not read the array
    gp.set_byte_enable_length(8);
    CHECK(axi::refuse_unsupported_attributes(gp));
    CHECK(gp.get_response_status() == tlm::TLM_BYTE_ENABLE_ERROR_RESPONSE);
}

TEST_CASE("The DDR controller refuses a masked write and a streaming burst, and writes nothing", "[platform][ddr][tlm]") {
    platform::ddr4_controller ddr("ddr");
    tlm::tlm_response_status masked = tlm::TLM_OK_RESPONSE, streaming = tlm::TLM_OK_RESPONSE;
    std::vector<std::uint8_t> after_masked, after_streaming;
    test::test_initiator cpu("cpu", [&](test::test_initiator& self) {
        masked = write_with(self, 0x1000, kSixteenOnes, kFirstWordEnabled);
        streaming = write_with(self, 0x2000, kSixteenOnes, {}, 4);
        self.read(0x1000, 16);
        after_masked = self.buffer;
        self.read(0x2000, 16);
        after_streaming = self.buffer;
    });
    cpu.socket.bind(ddr.target_socket);
    sc_core::sc_start();
    CHECK(masked == tlm::TLM_BYTE_ENABLE_ERROR_RESPONSE);
    CHECK(streaming == tlm::TLM_BURST_ERROR_RESPONSE);
    CHECK(after_masked == std::vector<std::uint8_t>(16, 0));   // the DRAM as it was
    CHECK(after_streaming == std::vector<std::uint8_t>(16, 0));
    CHECK(ddr.stats().writes == 0);
    CHECK(ddr.stats().reads == 2);
}

TEST_CASE("An HP port refuses a masked write before it takes a queue entry or issues a burst", "[platform][hp][tlm]") {
    platform::hp_port hp("S_AXI_HP0_FPD");
    platform::axi_interconnect ic("ic");
    platform::ddr4_controller ddr("ddr");
    tlm::tlm_response_status masked = tlm::TLM_OK_RESPONSE;
    test::test_initiator pl("pl", [&](test::test_initiator& self) { masked = write_with(self, 0x1000, kSixteenOnes, kFirstWordEnabled); });
    pl.socket.bind(hp.s_axi);
    hp.m_axi_ps.bind(ic.s_axi_hp0_fpd);
    ic.ddr.bind(ddr.target_socket);
    sc_core::sc_start();
    CHECK(masked == tlm::TLM_BYTE_ENABLE_ERROR_RESPONSE);
    CHECK(hp.stats().write_transactions == 0);
    CHECK(hp.stats().ps_bursts == 0);
    CHECK(ddr.stats().writes == 0);
}

TEST_CASE("The AXI BRAM controller refuses a masked write: the array keeps its words and no access is counted", "[platform][bram][tlm]") {
    platform::bram_array arr("arr", {.depth = 16, .width_bits = 32});
    platform::axi_bram_controller ctl("ctl");
    tlm::tlm_response_status masked = tlm::TLM_OK_RESPONSE;
    test::test_initiator apu("apu", [&](test::test_initiator& self) { masked = write_with(self, 0, kSixteenOnes, kFirstWordEnabled); });
    apu.socket.bind(ctl.s_axi);
    ctl.bram_port.bind(arr.s_port);
    sc_core::sc_start();
    CHECK(masked == tlm::TLM_BYTE_ENABLE_ERROR_RESPONSE);
    CHECK(arr.peek(0) == 0);
    CHECK(ctl.stats().writes == 0);
}

TEST_CASE("A BRAM array refuses a streaming burst on its own port and keeps its words", "[platform][bram][tlm]") {
    platform::bram_array arr("arr", {.depth = 16, .width_bits = 32});
    tlm::tlm_response_status streaming = tlm::TLM_OK_RESPONSE;
    test::test_initiator acc("acc", [&](test::test_initiator& self) { streaming = write_with(self, 0, kSixteenOnes, {}, 4); });
    acc.socket.bind(arr.s_port);
    sc_core::sc_start();
    CHECK(streaming == tlm::TLM_BURST_ERROR_RESPONSE);
    CHECK(arr.peek(0) == 0);
}

TEST_CASE("The AXI Timer refuses a register write with byte enables and keeps the register", "[platform][timer][tlm]") {
    platform::axi_timer timer("axi_timer_0");
    tlm::tlm_response_status masked = tlm::TLM_OK_RESPONSE;
    std::uint32_t load_register = 1;
    test::test_initiator cpu("cpu", [&](test::test_initiator& self) {
        masked = write_with(self, platform::axi_timer_reg::tlr0, {0x78, 0x56, 0x34, 0x12}, {0xff, 0xff, 0xff, 0xff});
        load_register = self.read32(platform::axi_timer_reg::tlr0, sc_core::SC_ZERO_TIME);
    });
    cpu.socket.bind(timer.s_axi);
    sc_core::sc_start();
    CHECK(masked == tlm::TLM_BYTE_ENABLE_ERROR_RESPONSE);
    CHECK(load_register == 0);   // TLR0 after reset (PG079)
}
