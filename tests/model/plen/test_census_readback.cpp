// The census words the best-match stage reads back from DDR are checked against the words the
// census stage wrote (frame_context::verify_census_readback): the search takes its codes from the
// kernels, so this check is what ties the DDR data path to the golden comparison.
#include <catch2/catch.hpp>

#include <cmath>

#include "model/plen/frame_context.h"
#include "tests/support/hex_calibration.h"

using namespace plensim;
using namespace plensim::plen;

namespace {

// A 61 x 13 frame with its census scratch at 0x1000 and a distinct code per pixel (the pixel's
// index), as the census stage leaves it; row by row unless the design says otherwise.
struct scratch_frame {
    frame_context f;
    explicit scratch_frame(const PlenDesign& design = {}) : f{design, OperatorLatencies{}, test::hex_calibration(), 61, 13} {
        f.geometry = compute_mla_geometry(f.lattice, f.calibration, f.width, f.height);
        f.census = Plane<CensusCode>(f.width, f.height);
        for (std::size_t p = 0; p < f.census.size(); ++p) f.census.data[p] = static_cast<CensusCode>(p);
        f.census_addr = 0x1000;
    }
    // The `count` words from position `position` of slice `slice` on, as the census stage writes them
    // to DDR: slice-major, little endian, one after another (across the slice's end into the next).
    // Built from the pixel's coordinates here (a row is a slice of a row scan, a column of a column
    // scan; the code is the pixel's index, the label above the code's w^2 - 1 bits), not with the
    // frame's own pixel_of / census_word_of that verify_census_readback uses.
    [[nodiscard]] std::vector<std::uint8_t> words_from(int slice, int position, int count) const {
        const int word_bytes = f.census_code_bytes();
        const bool rows = f.design.scan == ScanOrder::row_major;
        const int slice_length = rows ? f.width : f.height;
        const int window = f.design.algorithm.census_window;
        std::vector<std::uint8_t> bytes(static_cast<std::size_t>(count * word_bytes));
        for (int k = 0; k < count; ++k) {
            const int index = slice * slice_length + position + k;
            const int x = rows ? index % slice_length : index / slice_length;
            const int y = rows ? index / slice_length : index % slice_length;
            const std::uint64_t word = static_cast<std::uint64_t>(y * 61 + x) |
                                       static_cast<std::uint64_t>(pixel_label(f.geometry, x, y)) << (window * window - 1);
            for (int b = 0; b < word_bytes; ++b) bytes[static_cast<std::size_t>(k * word_bytes + b)] = static_cast<std::uint8_t>(word >> (8 * b));
        }
        return bytes;
    }
    [[nodiscard]] std::vector<std::uint8_t> row_bytes(int y) const { return words_from(y, 0, f.width); }
};

}  // namespace

TEST_CASE("A census row read back as written: its 61 words are checked and none differs", "[census_readback]") {
    scratch_frame s;
    const std::vector<std::uint8_t> row = s.row_bytes(5);
    s.f.verify_census_readback(s.f.census_word_addr(0, 5), row.data(), row.size());
    CHECK(s.f.census_readback.words_checked == 61);
    CHECK(s.f.census_readback.words_differing == 0);
}

TEST_CASE("A census word with one bit flipped on its way through DDR is counted as differing", "[census_readback]") {
    scratch_frame s;
    std::vector<std::uint8_t> row = s.row_bytes(5);
    row[static_cast<std::size_t>(7 * s.f.census_code_bytes())] ^= 0x01;   // the low code bit of pixel (7, 5)
    s.f.verify_census_readback(s.f.census_word_addr(0, 5), row.data(), row.size());
    CHECK(s.f.census_readback.words_checked == 61);
    CHECK(s.f.census_readback.words_differing == 1);
}

TEST_CASE("Census words read from the wrong address (one word on) all differ", "[census_readback]") {
    scratch_frame s;
    const std::vector<std::uint8_t> row = s.row_bytes(5);
    // Row 5's words taken for those of (1, 5) .. (0, 6): each pixel's code is its own index, so
    // every word is its neighbour's.
    s.f.verify_census_readback(s.f.census_word_addr(1, 5), row.data(), row.size());
    CHECK(s.f.census_readback.words_differing == 61);
}

TEST_CASE("A word read from before the census scratch counts as differing", "[census_readback]") {
    scratch_frame s;
    const std::vector<std::uint8_t> row = s.row_bytes(0);
    s.f.verify_census_readback(s.f.census_addr - static_cast<std::uint64_t>(s.f.census_code_bytes()), row.data(),
                               static_cast<std::uint64_t>(s.f.census_code_bytes()));
    CHECK(s.f.census_readback.words_checked == 1);
    CHECK(s.f.census_readback.words_differing == 1);
}

TEST_CASE("The census word of a pixel holds its code and, above the code's 24 bits, its lens label", "[census_readback]") {
    scratch_frame s;
    // 5 x 5 census (the default window): 24 code bits, then the 8-bit label (kernels/census.h)
    const std::uint64_t word = s.f.census_word_of(30, 6);
    CHECK((word & 0xFFFFFFu) == 6u * 61u + 30u);
    CHECK(word >> 24 == pixel_label(s.f.geometry, 30, 6));
}

TEST_CASE("A column scan's words of 8 bytes (7 x 7 census) read across a column's end are checked against their pixels", "[census_readback]") {
    PlenDesign d;
    d.scan = ScanOrder::column_major;
    d.algorithm.census_window = 7;   // 48 code bits + 8 label bits: 8-byte words
    scratch_frame s(d);
    REQUIRE(s.f.census_code_bytes() == 8);
    // Column 4's last 3 words (y 10..12) and column 5's first 2 (y 0, 1), in one read
    const std::vector<std::uint8_t> run = s.words_from(4, 10, 5);
    s.f.verify_census_readback(s.f.census_word_addr(4, 10), run.data(), run.size());
    CHECK(s.f.census_readback.words_checked == 5);
    CHECK(s.f.census_readback.words_differing == 0);
}

TEST_CASE("A read that starts inside a census word holds no word of the scratch: its 8 bytes are 2 differing words", "[census_readback]") {
    scratch_frame s;
    const std::vector<std::uint8_t> row = s.row_bytes(2);
    // 8 bytes from 2 bytes into pixel (3, 2)'s word: as many words of 4 bytes as it holds bytes for
    s.f.verify_census_readback(s.f.census_word_addr(3, 2) + 2, row.data(), 8);
    CHECK(s.f.census_readback.words_checked == 2);
    CHECK(s.f.census_readback.words_differing == 2);
}
