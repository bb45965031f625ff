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
    const std::vector<BufferSpec> specs = buffer_specs(d, lattice, 18, w, h, h);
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
    const std::vector<BufferSpec> specs = buffer_specs(d, r5_lattice(512, 512), 18, 512, 512, 512);
    const auto it = std::find_if(specs.begin(), specs.end(), [](const BufferSpec& s) { return s.name == "image_stripe_buffer"; });
    REQUIRE(it != specs.end());
    CHECK(it->depth_words == 32 * 512);
    CHECK(it->width_bits == 8);
    CHECK(platform::bram18k_of(bram_params_of(*it)) == 8);
}

TEST_CASE("A row-major image needs no stripe buffer", "[plen][bram]") {
    PlenDesign d = design_with(CensusNeighbourhood::image);
    d.scan = ScanOrder::column_major;
    d.memory.image_layout = ImageLayout::row_major;
    const std::vector<BufferSpec> specs = buffer_specs(d, r5_lattice(512, 512), 18, 512, 512, 512);
    CHECK(std::none_of(specs.begin(), specs.end(), [](const BufferSpec& s) { return s.name == "image_stripe_buffer"; }));
}
