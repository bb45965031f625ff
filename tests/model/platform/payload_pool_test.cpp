// tlm/payload_pool.h: payloads reused across blocking transports, reset to a fresh payload's state.
#include <catch2/catch.hpp>

#include "tlm/payload_pool.h"

using namespace plensim;

TEST_CASE("payload_pool: leases one after another reuse a single payload", "[tlm][payload_pool]") {
  axi::payload_pool pool;
  tlm::tlm_generic_payload* first = nullptr;
  {
    axi::payload_pool::lease a = pool.acquire(axi::make_incr(64, 16));
    first = &a.payload();
  }
  axi::payload_pool::lease b = pool.acquire(axi::make_incr(64, 16));
  CHECK(&b.payload() == first);
  CHECK(pool.payloads_constructed() == 1);
}

TEST_CASE("payload_pool: leases held at once get distinct payloads", "[tlm][payload_pool]") {
  axi::payload_pool pool;
  axi::payload_pool::lease a = pool.acquire(axi::make_incr(64, 16));
  axi::payload_pool::lease b = pool.acquire(axi::make_lite());
  CHECK(&a.payload() != &b.payload());
  CHECK(pool.payloads_constructed() == 2);
  CHECK_FALSE(a.axi().lite);
  CHECK(b.axi().lite);
}

TEST_CASE("payload_pool: a reused payload comes back in a fresh payload's state with the new AXI attributes", "[tlm][payload_pool]") {
  axi::payload_pool pool;
  std::uint8_t data[64] = {};
  std::uint8_t enables[4] = {0xff, 0, 0xff, 0};
  {
    axi::payload_pool::lease a = pool.acquire(axi::make_incr(64, 16, /*id=*/7));
    tlm::tlm_generic_payload& gp = a.payload();
    gp.set_command(tlm::TLM_WRITE_COMMAND);
    gp.set_address(0x1000);
    gp.set_data_ptr(data);
    gp.set_data_length(64);
    gp.set_streaming_width(64);
    gp.set_byte_enable_ptr(enables);
    gp.set_byte_enable_length(4);
    gp.set_dmi_allowed(true);
    gp.set_response_status(tlm::TLM_OK_RESPONSE);
    a.axi().issuing_port = "hp0";
  }
  axi::payload_pool::lease b = pool.acquire(axi::make_incr(32, 16));
  const tlm::tlm_generic_payload& gp = b.payload();
  CHECK(gp.get_command() == tlm::TLM_IGNORE_COMMAND);
  CHECK(gp.get_address() == 0);
  CHECK(gp.get_data_ptr() == nullptr);
  CHECK(gp.get_data_length() == 0);
  CHECK(gp.get_byte_enable_ptr() == nullptr);
  CHECK(gp.get_byte_enable_length() == 0);
  CHECK_FALSE(gp.is_dmi_allowed());
  CHECK(gp.get_response_status() == tlm::TLM_INCOMPLETE_RESPONSE);
  // The extension found on the payload is the lease's, with the attributes of the second acquire.
  axi::axi_extension* ext = axi::find_axi(b.payload());
  REQUIRE(ext == &b.axi());
  CHECK(ext->id == 0);
  CHECK(ext->burst_len_beats == 2);   // 32 bytes at 16 bytes per beat
  CHECK(ext->issuing_port == nullptr);
}
