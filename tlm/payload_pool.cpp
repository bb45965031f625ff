#include "tlm/payload_pool.h"

namespace plensim::axi {

payload_pool::lease payload_pool::acquire(const axi_extension& ext) {
  std::unique_ptr<entry> e;
  if (free_.empty()) {
    e = std::make_unique<entry>();
    e->axi = &attach_axi(e->payload, ext);
    ++constructed_;
  } else {
    e = std::move(free_.back());
    free_.pop_back();
    *e->axi = ext;
  }
  tlm::tlm_generic_payload& gp = e->payload;
  gp.set_command(tlm::TLM_IGNORE_COMMAND);
  gp.set_address(0);
  gp.set_data_ptr(nullptr);
  gp.set_data_length(0);
  gp.set_streaming_width(0);
  gp.set_byte_enable_ptr(nullptr);
  gp.set_byte_enable_length(0);
  gp.set_dmi_allowed(false);
  gp.set_gp_option(tlm::TLM_MIN_PAYLOAD);
  gp.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
  return lease(*this, std::move(e));
}

}  // namespace plensim::axi
