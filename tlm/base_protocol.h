// What the TLM-2.0 base protocol asks of a target about the payload attributes it does not support
// (IEEE 1666-2011 §14.17): every slave of this model moves whole bytes, so a payload with byte
// enables (AXI WSTRB narrower than the beat) gets TLM_BYTE_ENABLE_ERROR_RESPONSE, and a streaming
// burst (a streaming width below the data length: one address written again and again) gets
// TLM_BURST_ERROR_RESPONSE, instead of being carried out as a plain transfer.
#pragma once

#include <tlm>

namespace plensim::axi {

// Sets the error response and returns true when `gp` asks for byte enables or streaming; leaves
// `gp` untouched and returns false otherwise. Called first in a target's b_transport.
bool refuse_unsupported_attributes(tlm::tlm_generic_payload& gp);

}  // namespace plensim::axi
