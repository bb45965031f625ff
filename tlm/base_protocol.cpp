#include "tlm/base_protocol.h"

namespace plensim::axi {

bool refuse_unsupported_attributes(tlm::tlm_generic_payload& gp) {
  if (gp.get_byte_enable_ptr() != nullptr) {
    gp.set_response_status(tlm::TLM_BYTE_ENABLE_ERROR_RESPONSE);
    return true;
  }
  if (gp.get_streaming_width() < gp.get_data_length()) {
    gp.set_response_status(tlm::TLM_BURST_ERROR_RESPONSE);
    return true;
  }
  return false;
}

}  // namespace plensim::axi
