// Frame buffers in DDR (Fig. 15): the pixel of each stored element, one by one and by cursor.
#include <catch2/catch.hpp>

#include "model/plen/census_stage.h"
#include "tests/support/hex_calibration.h"

using namespace plensim;
using namespace plensim::plen;

namespace {

// Every start element, walked to the end of the buffer, gives frame_pixel_at_element's pixels.
void require_cursor_matches(const frame_context& f) {
    const std::uint64_t n = static_cast<std::uint64_t>(f.width) * static_cast<std::uint64_t>(f.height);
    for (std::uint64_t first = 0; first < n; first += 37) {
        frame_element_cursor at(f, first);
        for (std::uint64_t e = first; e < n; ++e, at.next()) REQUIRE(at.pixel() == frame_pixel_at_element(f, e));
    }
}

}  // namespace

TEST_CASE("Column blocks of 92 on a 200-pixel row: element 7 * 92 is the first pixel of row 7", "[frame_layout]") {
    PlenDesign d;
    d.memory.image_layout = ImageLayout::column_blocks;
    d.memory.block_columns = 92;
    const frame_context f(d, OperatorLatencies{}, test::hex_calibration(), 200, 9);
    // Stripe 0 holds columns 0..91 row by row: element 7 * 92 is (x 0, y 7) = pixel 7 * 200.
    CHECK(frame_pixel_at_element(f, 7 * 92) == 7u * 200u);
    // Stripe 2 holds the last 200 - 184 = 16 columns: its first element is 9 * 92 * 2, pixel (184, 0).
    CHECK(frame_pixel_at_element(f, 9 * 92 * 2) == 184u);
    CHECK(frame_pixel_at_element(f, 9 * 92 * 2 + 17) == 200u + 185u);   // (185, 1)
}

TEST_CASE("The element cursor walks the column-block layout like frame_pixel_at_element, partial stripe included",
          "[frame_layout]") {
    PlenDesign d;
    d.memory.image_layout = ImageLayout::column_blocks;
    d.memory.block_columns = 92;
    require_cursor_matches(frame_context(d, OperatorLatencies{}, test::hex_calibration(), 200, 9));
}

TEST_CASE("The element cursor walks the row-major layout like frame_pixel_at_element", "[frame_layout]") {
    PlenDesign d;
    require_cursor_matches(frame_context(d, OperatorLatencies{}, test::hex_calibration(), 61, 13));
}
