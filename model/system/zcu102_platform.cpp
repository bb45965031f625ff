#include "model/system/zcu102_platform.h"

#include <algorithm>
#include <stdexcept>

namespace plensim::system {

namespace {
constexpr std::size_t dbg_chunk_bytes = std::size_t{1} << 20;  // unsigned data length per debug call
}

zcu102_platform::zcu102_platform(sc_core::sc_module_name name, const config::Config& cfg, zcu102_options options)
    : zcu102_platform(name, platform::platform_params_from_config(cfg), options) {}

zcu102_platform::zcu102_platform(sc_core::sc_module_name name, const platform::platform_params& params,
                                 zcu102_options options)
    : sc_module(name),
      apu("apu"),
      p_(params),
      options_(options),
      ddr_("ddr4_controller", p_.ddr4),
      ic_("axi_interconnect", p_.axi_interconnect),
      router_("hpm0_address_map"),
      timer_("axi_timer_0", p_.axi_timer),
      gic_("gic", p_.gic),
      irq_f2p_("IRQ_F2P", platform::gic_f2p_lines) {
  ic_.ddr.bind(ddr_.target_socket);

  const std::array ic_hp{&ic_.s_axi_hp0_fpd, &ic_.s_axi_hp1_fpd, &ic_.s_axi_hp2_fpd, &ic_.s_axi_hp3_fpd};
  for (unsigned n = 0; n < platform::hp_port_count; ++n) {
    const std::string hp_name = "S_AXI_HP" + std::to_string(n) + "_FPD";
    hp_[n] = std::make_unique<platform::hp_port>(hp_name.c_str(), p_.hp_port);
    if (options_.check_protocol) {
      hp_ps_chk_[n] = make_checker("chk_hp" + std::to_string(n) + "_ps", p_.hp_port_ps_checker);
      hp_[n]->m_axi_ps.bind(hp_ps_chk_[n]->target_socket);
      hp_ps_chk_[n]->initiator_socket.bind(*ic_hp[n]);
    } else {
      hp_[n]->m_axi_ps.bind(*ic_hp[n]);
    }
    hp_s_axi_[n] = std::make_unique<tlm::tlm_target_socket<>>(("s_axi_hp" + std::to_string(n) + "_fpd").c_str());
    hp_tie_off_[n] = std::make_unique<tlm_utils::simple_initiator_socket_optional<zcu102_platform>>(
        ("hp" + std::to_string(n) + "_unused").c_str());
    if (options_.check_protocol) {
      hp_chk_[n] = make_checker("chk_hp" + std::to_string(n), p_.hp_port_checker);
      hp_chk_[n]->initiator_socket.bind(hp_[n]->s_axi);
      hp_s_axi_[n]->bind(hp_chk_[n]->target_socket);  // hierarchical
    } else {
      hp_s_axi_[n]->bind(hp_[n]->s_axi);  // hierarchical
    }
  }

  apu.bind(ic_.apu_hpm0);
  if (options_.check_protocol) {
    hpm0_chk_ = make_checker("chk_hpm0", p_.hpm0_checker);
    ic_.m_axi_hpm0_fpd.bind(hpm0_chk_->target_socket);
    hpm0_chk_->initiator_socket.bind(router_.target_socket);
  } else {
    ic_.m_axi_hpm0_fpd.bind(router_.target_socket);
  }
  bool timer_bound = false;
  bind_pl_slave(timer_.s_axi, p_.address_map.axi_timer, "axi_timer_0", timer_bound);

  gic_.irq_f2p.bind(irq_f2p_);
}

unsigned zcu102_platform::index(int n, unsigned count, const char* what) {
  if (n < 0 || static_cast<unsigned>(n) >= count)
    throw std::out_of_range(std::string("zcu102_platform: ") + what + " " + std::to_string(n) + " out of range");
  return static_cast<unsigned>(n);
}

tlm::tlm_target_socket<>& zcu102_platform::hp_port_socket(int n) {
  return *hp_s_axi_[index(n, platform::hp_port_count, "HP port")];
}

sc_core::sc_signal<bool>& zcu102_platform::irq_line(int n) {
  return irq_f2p_[index(n, platform::gic_f2p_lines, "IRQ_F2P line")];
}

const platform::hp_port& zcu102_platform::hp_port(int n) const {
  return *hp_[index(n, platform::hp_port_count, "HP port")];
}

const axi::protocol_checker* zcu102_platform::hp_port_checker(int n) const {
  return hp_chk_[index(n, platform::hp_port_count, "HP port")].get();
}

std::unique_ptr<axi::protocol_checker> zcu102_platform::make_checker(const std::string& name,
                                                                     axi::protocol_checker_params params) const {
  params.report_errors = options_.report_protocol_errors;
  return std::make_unique<axi::protocol_checker>(name.c_str(), params);
}

const axi::protocol_checker* zcu102_platform::hp_port_ps_checker(int n) const {
  return hp_ps_chk_[index(n, platform::hp_port_count, "HP port")].get();
}

void zcu102_platform::bind_pl_slave(tlm::tlm_target_socket<>& socket, const platform::address_range& range,
                                    const std::string& label, bool& bound) {
  if (bound) throw std::logic_error("zcu102_platform: " + label + " is already bound");
  router_.initiator_socket.bind(socket);
  router_.map(router_ports_++, range.base_bytes, range.size_bytes, label);  // index = binding order
  bound = true;
}

void zcu102_platform::bind_plen_control(tlm::tlm_target_socket<>& s_axi_control) {
  bind_pl_slave(s_axi_control, p_.address_map.plen_control, "plen_control", plen_control_bound_);
}

void zcu102_platform::bind_bram_controller(tlm::tlm_target_socket<>& s_axi) {
  bind_pl_slave(s_axi, p_.address_map.axi_bram_controller, "axi_bram_controller", bram_controller_bound_);
}

void zcu102_platform::before_end_of_elaboration() {
  // An HP port the design did not bind gets a tie-off initiator that never issues.
  for (unsigned n = 0; n < platform::hp_port_count; ++n)
    if (hp_s_axi_[n]->get_base_port().bind_count() == 0) hp_tie_off_[n]->bind(*hp_s_axi_[n]);
}

void zcu102_platform::transport_dbg(tlm::tlm_command cmd, std::uint64_t addr, unsigned char* data,
                                    std::size_t size_bytes) {
  for (std::size_t done = 0; done < size_bytes;) {
    const auto len = static_cast<unsigned>(std::min(dbg_chunk_bytes, size_bytes - done));
    tlm::tlm_generic_payload gp;
    gp.set_command(cmd);
    gp.set_address(addr + done);
    gp.set_data_ptr(data + done);
    gp.set_data_length(len);
    gp.set_streaming_width(len);
    gp.set_byte_enable_ptr(nullptr);
    // The controller's own target socket: usable during elaboration too (before sc_start).
    if (ddr_.target_socket.get_base_interface().transport_dbg(gp) != len)
      throw std::out_of_range("zcu102_platform: DDR debug access outside the DDR (address " +
                              std::to_string(addr + done) + ", " + std::to_string(len) + " bytes)");
    done += len;
  }
}

void zcu102_platform::ddr_write_dbg(std::uint64_t addr, const void* data, std::size_t size_bytes) {
  // A write payload's data is only read by the target.
  transport_dbg(tlm::TLM_WRITE_COMMAND, addr, static_cast<unsigned char*>(const_cast<void*>(data)), size_bytes);
}

void zcu102_platform::ddr_read_dbg(std::uint64_t addr, void* data, std::size_t size_bytes) {
  transport_dbg(tlm::TLM_READ_COMMAND, addr, static_cast<unsigned char*>(data), size_bytes);
}

zcu102_stats zcu102_platform::stats() const {
  zcu102_stats s;
  s.ddr = ddr_.stats();
  for (unsigned n = 0; n < platform::hp_port_count; ++n) s.hp[n] = hp_[n]->stats();
  s.interconnect = ic_.stats();
  s.interrupts_raised = gic_.interrupts_raised();
  s.hpm0_decode_errors = router_.decode_errors();
  auto count = [&s](const axi::protocol_checker& c) {
    if (s.first_protocol_violation.empty() && !c.violations().empty()) s.first_protocol_violation = c.violations().front();
    s.protocol_violations += c.violations().size();
  };
  for (const auto& c : hp_chk_)
    if (c) count(*c);
  for (const auto& c : hp_ps_chk_)
    if (c) count(*c);
  if (hpm0_chk_) count(*hpm0_chk_);
  return s;
}

void zcu102_platform::trace(trace::vcd_sink* vcd) {
  if (vcd == nullptr) return;
  ddr_.trace(vcd);
  for (auto& hp : hp_) hp->trace(vcd);
  timer_.trace(vcd);
  for (unsigned n = 0; n < platform::gic_f2p_lines; ++n)
    vcd->add(irq_f2p_[n], std::string(name()) + ".IRQ_F2P_" + std::to_string(n));
}

}  // namespace plensim::system
