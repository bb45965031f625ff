#pragma once
// The Plen-Module's BRAM buffers as HLS binds them for a design and a frame: what plen_module
// instantiates, and what `validity_lut_in_bram: auto` weighs against the device before it does.
#include <cstdint>
#include <string>
#include <vector>

#include "kernels/lattice.h"
#include "model/platform/bram_array.h"
#include "model/plen/plen_design.h"

namespace plensim::plen {

struct BufferSpec {
    std::string name;
    std::uint64_t depth_words = 0;
    unsigned width_bits = 0;
    PartitionType partition = PartitionType::none;
    unsigned factor = 1;
    bool bus_port_given_out = false;   // the AXI BRAM controller reads it (the result buffer)
};

// Upper bound of the lenses that can own a pixel of a w x h frame (lattice points within one pitch
// of the frame): sizes the validity LUT's entries as an HLS designer would type them for the camera.
int lens_count_bound(const LensLattice& lattice, int w, int h);

// Bits of a pixel's lens index label (0 = invalid, else its lens + 1): the validity LUT's entry width.
// (The census words and the line buffer carry the 8-bit local label, kernels/census.h.)
unsigned lens_label_bits(const LensLattice& lattice, int w, int h);

// The buffers of `design` (C0 already resolved) for a w x h frame scanned along slices of
// `slice_length` pixels; `target_count` and the lattice's pitch size the per-lens buffer, and with
// `candidates_per_target` (M) the match channel's word.
std::vector<BufferSpec> buffer_specs(const PlenDesign& design, const LensLattice& lattice, std::size_t target_count,
                                     int candidates_per_target, int width, int height, int slice_length);

// Bits of a best match in the match channel: a target index or "no match" (n_T + 1 values) beside
// a candidate index (M values), e.g. 5 + 5 = 10 for the R5 plan's 18 targets of 22 candidates.
unsigned match_word_bits(std::size_t target_count, int candidates_per_target);

// The circular census buffer of Fig. 16 alone (census_storage: bram), and its word: the code and
// the pixel's local lens label.
BufferSpec census_buffer_spec(const PlenDesign& design, int slice_length);
unsigned census_buffer_word_bits(const PlenDesign& design);

platform::array_partition to_platform(PartitionType p);
platform::bram_array_params bram_params_of(const BufferSpec& spec);
std::uint64_t bram18k_of(const std::vector<BufferSpec>& specs);

}  // namespace plensim::plen
