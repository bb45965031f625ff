#pragma once
// Census transform (BS1ct; Eqs. 13-14). An image reader streams the raw image from DDR through
// the image HP ports into a line buffer of (window + 1) slices; the pipelined census loop
// consumes it one pixel per II and hands the codes to the best-match stage (BRAM buffer) or
// writes them to DDR. Data: kernels' census_at.
#include <systemc>

#include "model/plen/frame_context.h"

namespace plensim::plen {

class census_stage : public sc_core::sc_module {
public:
    sc_core::sc_out<bool> busy;

    census_stage(sc_core::sc_module_name name, frame_context& frame, const sc_core::sc_event& start);

private:
    void read_image();   // m_axi reads, runs ahead of the census loop as far as the line buffer allows
    void transform();
    frame_context& f_;
    const sc_core::sc_event& start_;
};

// Byte runs of one image slice in DDR for the design's layout (Fig. 15): {address, bytes}.
struct byte_run {
    std::uint64_t addr;
    std::uint64_t bytes;
};
std::vector<byte_run> image_slice_runs(const frame_context& f, int slice);
// Image pixel stored at `offset` bytes from the image base address.
std::size_t image_pixel_at_offset(const frame_context& f, std::uint64_t offset);

}  // namespace plensim::plen
