// Optional VCD hooks: free when off (nullptr), produce a file when on.
#include <unistd.h>

#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include "model/platform/ddr4_controller.h"
#include "model/platform/hp_port.h"
#include "platform_test_util.h"

using namespace plensim;

TEST_CASE("platform trace hooks ignore a null trace file and write a VCD when given one", "[platform][trace]") {
  platform::ddr4_controller ddr("ddr");
  platform::hp_port hp("S_AXI_HP0_FPD");
  test::test_initiator pl("pl", [](test::test_initiator& self) {
    const auto ext = axi::make_incr(256, 16);
    self.read(0, 256, &ext);
  });
  pl.socket.bind(hp.s_axi);
  hp.m_axi_ps.bind(ddr.target_socket);
  ddr.trace(nullptr);
  hp.trace(nullptr);
  const auto path = std::filesystem::temp_directory_path() / ("plensim_platform_trace_" + std::to_string(::getpid()));
  sc_core::sc_trace_file* tf = sc_core::sc_create_vcd_trace_file(path.c_str());
  trace::vcd_sink vcd(tf);
  ddr.trace(&vcd);
  hp.trace(&vcd);
  sc_core::sc_start(1, sc_core::SC_US);
  sc_core::sc_close_vcd_trace_file(tf);
  CHECK(std::filesystem::file_size(path.string() + ".vcd") > 0);
  CHECK(hp.stats().read_transactions == 1);
  std::filesystem::remove(path.string() + ".vcd");
}
