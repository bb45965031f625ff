#pragma once
// Depth evaluation and output (BS1de; Eqs. 3, 10): virtual depth per pixel from its best match
// in the design's arithmetic, written to the depth map in DDR (row-major float32) through the
// output HP port. The frame is done when the last write response has returned.
#include <functional>

#include <systemc>

#include "model/plen/frame_context.h"

namespace plensim::plen {

class depth_stage : public sc_core::sc_module {
public:
    sc_core::sc_out<bool> busy;
    sc_core::sc_out<bool> stalled;   // waiting for memory (the depth map's last write response)

    depth_stage(sc_core::sc_module_name name, frame_context& frame, const sc_core::sc_event& start,
                std::function<void()> on_frame_done);

private:
    void run();
    frame_context& f_;
    const sc_core::sc_event& start_;
    std::function<void()> on_frame_done_;
};

}  // namespace plensim::plen
