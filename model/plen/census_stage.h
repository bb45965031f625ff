#pragma once
// Census transform (BS1ct; Eqs. 13-14). An image reader streams the raw image from DDR through
// the image HP ports into a line buffer of (window + 1) slices; the pipelined census loop
// consumes it one pixel per II and hands the codes to the best-match stage (BRAM buffer) or
// writes them to DDR. Data: kernels' SliceCensus (= census_at per pixel).
#include <cstdint>
#include <vector>

#include <systemc>

#include "model/plen/frame_context.h"
#include "model/plen/slice_channel.h"

namespace plensim::plen {

class census_stage : public sc_core::sc_module {
public:
    sc_core::sc_out<bool> busy;
    sc_core::sc_out<bool> stalled;   // waiting for memory: image data, room in the m_axi adapter for codes
    sc_core::sc_out<bool> blocked;   // waiting for room in the output channel (back-pressure)

    census_stage(sc_core::sc_module_name name, frame_context& frame, const sc_core::sc_event& start);

private:
    void read_image();   // m_axi reads, runs ahead of the census loop as far as the line buffer allows
    void transform();
    // With the codes in DDR, the m_axi adapter's write side: issues each handed-over slice's codes
    // as its outstanding writes free, while the census loop computes the next slice, and then hands
    // the slice to the best-match stage (its ready time is the writes' completion). Holds one slice.
    void write_codes();
    frame_context& f_;
    const sc_core::sc_event& start_;
    std::vector<std::uint8_t> codes_being_written_;
    slice_channel to_adapter_{"census_code_writes", 1};   // the slices handed over, and those all issued
};

// Runs of one slice of a frame buffer in DDR for the design's layout (Fig. 15): {address, bytes}.
// The image's layout (1 byte per pixel), and the depth map's (4) except under a column scan of
// column blocks, where it is stored column by column (depth_stage). With column blocks under a
// column scan a whole stripe is one run, issued with the stripe's first slice.
std::vector<byte_run> frame_slice_runs(const frame_context& f, int slice, std::uint64_t base, unsigned element_bytes);
// Pixel (row-major index) of the element stored at `element` elements from a frame buffer's base.
std::size_t frame_pixel_at_element(const frame_context& f, std::uint64_t element);

// The depth map's layout: the frame's, except under a column scan of column blocks, where it is
// stored slice by slice (each column one contiguous run), so that no stripe of results waits on
// chip for its last column. depth_pixel_at_element is the pixel of a depth-map element.
bool depth_map_by_slices(const frame_context& f);
std::size_t depth_pixel_at_element(const frame_context& f, std::uint64_t element);

// The pixels of consecutive elements of a frame buffer, from `first_element` on: the same as
// frame_pixel_at_element(f, first_element + k) for k = 0, 1, ..., without a division per element.
class frame_element_cursor {
public:
    frame_element_cursor(const frame_context& f, std::uint64_t first_element);
    [[nodiscard]] std::size_t pixel() const { return row_ * width_ + x0_ + col_; }
    void next() {
        if (!blocks_) {
            ++row_;   // row-major layout: element = pixel (row_ counts pixels, width_ = 1)
            return;
        }
        if (++col_ < cols_) return;
        col_ = 0;
        if (++row_ < height_) return;
        row_ = 0;   // next stripe of column blocks
        x0_ += block_;
        cols_ = std::min(block_, width_ - x0_);
    }

private:
    bool blocks_;
    std::size_t width_, height_, block_;
    std::size_t x0_ = 0, cols_ = 0, row_ = 0, col_ = 0;   // stripe's first column and width; position in it
};

}  // namespace plensim::plen
