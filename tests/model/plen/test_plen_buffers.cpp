// The Plen-Module's BRAM buffers (model/plen/plen_buffers.h): widths and BRAM_18K as HLS binds them
// for a design and a frame.
#include <catch2/catch.hpp>

#include <algorithm>

#include "kernels/scenes.h"
#include "kernels/synth_camera.h"
#include "model/plen/plen_buffers.h"

using namespace plensim;
using namespace plensim::plen;

namespace {

// The R5-like camera of the embedded scene (23.2 px lenses), for a frame of w x h pixels.
LensLattice r5_lattice(int w, int h) { return LensLattice(builtin_scene("r5_default").calibration, w, h); }

PlenDesign design_with(CensusNeighbourhood neighbourhood) {
    PlenDesign d;
    d.algorithm.census_window = 5;
    d.algorithm.census_neighbourhood = neighbourhood;
    d.census.line_buffer_partition = PartitionType::complete;   // one bank per window row + 1
    return d;
}

BufferSpec line_buffer_of(const PlenDesign& d, const LensLattice& lattice, int w, int h) {
    const std::vector<BufferSpec> specs = buffer_specs(d, lattice, 18, 22, w, h, h);
    const auto it = std::find_if(specs.begin(), specs.end(), [](const BufferSpec& s) { return s.name == "image_line_buffer"; });
    REQUIRE(it != specs.end());
    return *it;
}

}  // namespace

TEST_CASE("The image census line buffer holds the 8-bit pixels only", "[plen][bram]") {
    const LensLattice lattice = r5_lattice(512, 512);
    const BufferSpec b = line_buffer_of(design_with(CensusNeighbourhood::image), lattice, 512, 512);
    CHECK(b.width_bits == 8);
    CHECK(b.depth_words == 6 * 512);   // window 5: six slices of 512 pixels
}

TEST_CASE("The micro_image census carries each pixel's 8-bit local lens label beside it in the line buffer", "[plen][bram]") {
    // 8 bits: the local label of kernels/census.h, whatever the lens count (the validity LUT's
    // lens-index entries are 10 bits on this frame).
    const LensLattice lattice = r5_lattice(512, 512);
    const BufferSpec b = line_buffer_of(design_with(CensusNeighbourhood::micro_image), lattice, 512, 512);
    CHECK(b.width_bits == 8 + 8);
    // Six banks of 512 x 18 bits: each still fits one RAMB18 (1K x 18), so 6 BRAM_18K either way.
    CHECK(platform::bram18k_of(bram_params_of(b)) == 6);
}

TEST_CASE("On a 2048-pixel slice the lens labels double the line buffer's BRAM_18K", "[plen][bram]") {
    // 2048 x 2048 frame: about 9 400 lenses, yet the local label stays 8 bits; a bank of 2048 words
    // of 8 bits is one RAMB18 (2K x 9), of 8 + 8 = 16 bits two (2 x 2K x 9): 6 banks -> 6 vs 12.
    const LensLattice lattice = r5_lattice(2048, 2048);
    const BufferSpec image = line_buffer_of(design_with(CensusNeighbourhood::image), lattice, 2048, 2048);
    const BufferSpec micro = line_buffer_of(design_with(CensusNeighbourhood::micro_image), lattice, 2048, 2048);
    CHECK(platform::bram18k_of(bram_params_of(image)) == 6);
    CHECK(platform::bram18k_of(bram_params_of(micro)) == 12);
}

TEST_CASE("A column scan of column blocks buffers one stripe of the image: 32 columns x 512 rows of 8 bits in 8 BRAM_18K", "[plen][bram]") {
    // Fig. 15b: the stripe is read in one go and waits until the line buffer took its last column;
    // 16384 bytes bind to RAMB18s of 2K x 9 (8 of them)
    PlenDesign d = design_with(CensusNeighbourhood::image);
    d.scan = ScanOrder::column_major;
    d.memory.image_layout = ImageLayout::column_blocks;
    d.memory.block_columns = 32;
    const std::vector<BufferSpec> specs = buffer_specs(d, r5_lattice(512, 512), 18, 22, 512, 512, 512);
    const auto it = std::find_if(specs.begin(), specs.end(), [](const BufferSpec& s) { return s.name == "image_stripe_buffer"; });
    REQUIRE(it != specs.end());
    CHECK(it->depth_words == 32 * 512);
    CHECK(it->width_bits == 8);
    CHECK(platform::bram18k_of(bram_params_of(*it)) == 8);
}

TEST_CASE("A match channel word holds a target index or none beside a candidate index: 5 + 5 bits for 18 targets of 22", "[plen][bram]") {
    // 18 targets + "no match" = 19 values: 5 bits; candidates 0..21: 5 bits (the R5 plan)
    CHECK(match_word_bits(18, 22) == 10);
    // the small scene's plan: 18 targets (5 bits), M = 16 candidates 0..15 (4 bits)
    CHECK(match_word_bits(18, 16) == 9);
    // 15 targets + none = 16 values: 4 bits; 16 candidates: 4 bits; one of each: 1 + 1
    CHECK(match_word_bits(15, 16) == 8);
    CHECK(match_word_bits(1, 1) == 2);
}

TEST_CASE("A match channel of 9-bit words binds to 2K x 9 RAMB18s: twice the results a block of 1K x 18 holds", "[plen][bram]") {
    PlenDesign d = design_with(CensusNeighbourhood::image);
    d.channel_depth_slices = 4;
    // 4 slices x 512 results = 2048 words: 9 bits (16 candidates) fit one 2K x 9 RAMB18, 10 bits
    // (22 candidates) take two of 1K x 18
    const auto channel_bram18k = [&](int candidates) {
        const std::vector<BufferSpec> specs = buffer_specs(d, r5_lattice(512, 512), 18, candidates, 512, 512, 512);
        const auto it = std::find_if(specs.begin(), specs.end(), [](const BufferSpec& s) { return s.name == "match_channel"; });
        REQUIRE(it != specs.end());
        return platform::bram18k_of(bram_params_of(*it));
    };
    CHECK(channel_bram18k(16) == 1);
    CHECK(channel_bram18k(22) == 2);
}

TEST_CASE("A row-major image needs no stripe buffer", "[plen][bram]") {
    PlenDesign d = design_with(CensusNeighbourhood::image);
    d.scan = ScanOrder::column_major;
    d.memory.image_layout = ImageLayout::row_major;
    const std::vector<BufferSpec> specs = buffer_specs(d, r5_lattice(512, 512), 18, 22, 512, 512, 512);
    CHECK(std::none_of(specs.begin(), specs.end(), [](const BufferSpec& s) { return s.name == "image_stripe_buffer"; }));
}
