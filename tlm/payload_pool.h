// Reusable generic payloads for blocking transport, each carrying one AXI extension attached once.
// The DDR-census designs issue about 14 M bursts per frame; a fresh payload per burst costs its
// extension array and its extension on the heap (13 % of such a run, docs/performance.md). A pool
// per issuing module hands out payloads for the duration of one b_transport call.
#pragma once

#include <memory>
#include <vector>

#include <tlm>

#include "tlm/axi_extension.h"

namespace plensim::axi {

class payload_pool {
  struct entry {
    tlm::tlm_generic_payload payload;
    axi_extension* axi = nullptr;   // owned by `payload`, which frees it when destroyed
  };

public:
  // A payload borrowed from the pool; returned to it when the lease ends. The pool must outlive
  // its leases.
  class lease {
  public:
    lease(payload_pool& pool, std::unique_ptr<entry> e) : pool_(&pool), entry_(std::move(e)) {}
    lease(lease&&) noexcept = default;
    lease& operator=(lease&&) = delete;
    lease(const lease&) = delete;
    lease& operator=(const lease&) = delete;
    ~lease() {
      if (entry_) pool_->free_.push_back(std::move(entry_));
    }
    tlm::tlm_generic_payload& payload() { return entry_->payload; }
    axi_extension& axi() { return *entry_->axi; }

  private:
    payload_pool* pool_;
    std::unique_ptr<entry> entry_;
  };

  // A payload in the state of a freshly constructed one (no data, TLM_INCOMPLETE_RESPONSE, no
  // byte enables, DMI not allowed), with its AXI extension set to `ext`.
  lease acquire(const axi_extension& ext);

  // Payloads constructed so far (the most ever leased at once).
  std::size_t payloads_constructed() const { return constructed_; }

private:
  std::vector<std::unique_ptr<entry>> free_;
  std::size_t constructed_ = 0;
};

}  // namespace plensim::axi
