#pragma once
// Pre-processing (BS1pp, BS2pp; Fig. 8): the MLA geometry from the calibration, published slice
// by slice to the census stage. Data: kernels' compute_mla_geometry. Time: the lens-grid loop,
// then the per-pixel classification loop (lens of each pixel, Eq. 12 validity).
#include <systemc>

#include "model/plen/frame_context.h"

namespace plensim::plen {

class preprocessing_stage : public sc_core::sc_module {
public:
    sc_core::sc_out<bool> busy;

    preprocessing_stage(sc_core::sc_module_name name, frame_context& frame, const sc_core::sc_event& start);

private:
    void run();
    frame_context& f_;
    const sc_core::sc_event& start_;
};

}  // namespace plensim::plen
