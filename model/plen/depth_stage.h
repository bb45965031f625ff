#pragma once
// Depth evaluation and output (BS1de; Eqs. 3, 10): virtual depth per pixel from its best match
// in the design's arithmetic, written to the depth map in DDR (row-major float32) through the
// output HP port. The frame is done when the last write response has returned.
#include <cstdint>
#include <functional>
#include <vector>

#include <systemc>

#include "model/plen/frame_context.h"
#include "model/plen/slice_channel.h"

namespace plensim::plen {

class depth_stage : public sc_core::sc_module {
public:
    sc_core::sc_out<bool> busy;
    sc_core::sc_out<bool> stalled;   // waiting for memory: room in the m_axi adapter, the depth map's last write response

    depth_stage(sc_core::sc_module_name name, frame_context& frame, const sc_core::sc_event& start,
                std::function<void()> on_frame_done);

private:
    // One m_axi write of a slice: its address and its float32 words.
    struct posted_write {
        std::uint64_t addr;
        std::vector<std::uint8_t> bytes;
    };
    void run();
    // The m_axi adapter's write side: issues each handed-over slice's writes as its outstanding
    // writes free, while the pipeline computes the next slice (HLS issues a write within its
    // iteration, so the compute hides behind the writes). Holds one slice: the stage waits to hand
    // over the next until the previous one is all issued.
    void issue_writes();
    frame_context& f_;
    std::vector<posted_write> slice_being_written_;
    slice_channel to_adapter_{"depth_writes", 1};   // the slices handed over, and those all issued
    sc_core::sc_time writes_done_ = sc_core::SC_ZERO_TIME;   // the last write response so far
    const sc_core::sc_event& start_;
    std::function<void()> on_frame_done_;
};

}  // namespace plensim::plen
