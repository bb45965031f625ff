#include "tlm/axi_extension.h"

namespace plensim::axi {

axi_extension make_incr(std::uint64_t bytes, unsigned beat_size_bytes, std::uint32_t id) {
  axi_extension e;
  e.id = id;
  e.beat_size_bytes = beat_size_bytes;
  e.burst_len_beats = static_cast<std::uint32_t>((bytes + beat_size_bytes - 1) / beat_size_bytes);
  e.burst = burst_type::incr;
  return e;
}

axi_extension make_incr(const burst& b, std::uint32_t id) {
  axi_extension e = make_incr(b.bytes, b.beat_bytes, id);
  e.burst_len_beats = b.beats;
  return e;
}

axi_extension make_lite() {
  axi_extension e;
  e.lite = true;
  e.burst_len_beats = 1;
  e.beat_size_bytes = axi_lite_width_bytes;
  return e;
}

axi_extension* find_axi(tlm::tlm_generic_payload& gp) {
  axi_extension* e = nullptr;
  gp.get_extension(e);
  return e;
}

axi_extension& attach_axi(tlm::tlm_generic_payload& gp, const axi_extension& ext) {
  auto* fresh = new axi_extension(ext);
  if (auto* old = gp.set_extension(fresh)) old->free();
  return *fresh;
}

}  // namespace plensim::axi
