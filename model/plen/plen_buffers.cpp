#include "model/plen/plen_buffers.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#include "kernels/census.h"
#include "model/plen/plen_schedule.h"

namespace plensim::plen {

platform::array_partition to_platform(PartitionType p) {
    switch (p) {
        case PartitionType::none: return platform::array_partition::none;
        case PartitionType::block: return platform::array_partition::block;
        case PartitionType::cyclic: return platform::array_partition::cyclic;
        case PartitionType::complete: return platform::array_partition::complete;
    }
    return platform::array_partition::none;
}

int lens_count_bound(const LensLattice& lattice, int w, int h) {
    const double d = lattice.diameter_px();
    int a_min = 0, a_max = 0, b_min = 0, b_max = 0;
    bool first = true;
    for (const Vec2 corner : {Vec2{-d, -d}, Vec2{w + d, -d}, Vec2{-d, h + d}, Vec2{w + d, h + d}}) {
        const LatticeCoord c = lattice.nearest_lens(corner);
        a_min = first ? c.a : std::min(a_min, c.a), a_max = first ? c.a : std::max(a_max, c.a);
        b_min = first ? c.b : std::min(b_min, c.b), b_max = first ? c.b : std::max(b_max, c.b);
        first = false;
    }
    int n = 0;
    for (int a = a_min - 2; a <= a_max + 2; ++a)
        for (int b = b_min - 2; b <= b_max + 2; ++b) {
            const Vec2 p = lattice.centre_px({a, b});
            n += p.x >= -d && p.x <= w + d && p.y >= -d && p.y <= h + d;
        }
    return n;
}

unsigned lens_label_bits(const LensLattice& lattice, int w, int h) {
    return static_cast<unsigned>(std::bit_width(static_cast<unsigned>(lens_count_bound(lattice, w, h))));
}

unsigned census_buffer_word_bits(const PlenDesign& design) {
    // An on-chip census word carries its pixel's local lens label beside the code: every candidate
    // must be checked against the target micro-image, up to M per cycle in the final design, which
    // the validity LUT's two ports could not serve; the LUT gives the reference pixel's validity and
    // the APU's read-back (with the LUT out of BRAM the reference label comes from its word too).
    // The local label (8 bits for any lens count) suffices: a candidate lies within a pitch or two
    // of its target lens, and lenses with one label are 15 pitches apart (kernels/census.h).
    return static_cast<unsigned>(census_bits(design.algorithm.census_window)) + kLocalLensLabelBits;
}

BufferSpec census_buffer_spec(const PlenDesign& design, int slice_length) {
    const BestMatchDesign& bm = design.best_match;
    const auto length = static_cast<std::uint64_t>(slice_length);
    // The 2-D partition [slice][position] by (F_s, F_p) gives F_s * F_p banks of
    // ceil(C0 / F_s) x ceil(R / F_p) words (HLS rounds a dimension up when the factor does not
    // divide it), like a 1-D cyclic partition by F_s * F_p of that many words in all.
    const auto fs = static_cast<std::uint64_t>(census_buffer_slices_factor(bm));
    const auto fp = static_cast<std::uint64_t>(census_buffer_positions_factor(bm));
    const std::uint64_t words = fs * fp * ((static_cast<std::uint64_t>(bm.buffer_slices) + fs - 1) / fs) * ((length + fp - 1) / fp);
    return {"census_buffer", words, census_buffer_word_bits(design),
            bm.buffer_partition == PartitionType::block ? PartitionType::cyclic : bm.buffer_partition,
            static_cast<unsigned>(bm.buffer_partition_slices_factor * bm.buffer_partition_positions_factor)};
}

unsigned match_word_bits(std::size_t target_count, int candidates_per_target) {
    // The target index or "no match" (n_T + 1 values), then the candidate's index (M values).
    const auto target_bits = static_cast<unsigned>(std::bit_width(target_count));
    const auto candidate_bits = static_cast<unsigned>(std::bit_width(static_cast<unsigned>(std::max(1, candidates_per_target) - 1)));
    return std::max(1u, target_bits) + std::max(1u, candidate_bits);
}

std::vector<BufferSpec> buffer_specs(const PlenDesign& design, const LensLattice& lattice, std::size_t target_count,
                                     int candidates_per_target, int width, int height, int slice_length) {
    std::vector<BufferSpec> specs;
    const int window = design.algorithm.census_window;
    const auto length = static_cast<std::uint64_t>(slice_length);
    const bool complete_rows = design.census.line_buffer_partition == PartitionType::complete;
    // A census restricted to the centre's micro-image compares only window pixels of the centre's
    // lens, so each pixel's local lens label (kernels/census.h) travels beside it in the line buffer.
    constexpr auto pixel_bits = static_cast<unsigned>(std::numeric_limits<decltype(GreyImage::data)::value_type>::digits);
    const unsigned line_buffer_bits =
        pixel_bits + (design.algorithm.census_neighbourhood == CensusNeighbourhood::micro_image ? kLocalLensLabelBits : 0u);
    specs.push_back({"image_line_buffer", static_cast<std::uint64_t>(window + 1) * length, line_buffer_bits,
                     complete_rows ? PartitionType::block : PartitionType::none,
                     complete_rows ? static_cast<unsigned>(window + 1) : 1u});
    if (design.memory.image_layout == ImageLayout::column_blocks && design.scan == ScanOrder::column_major)
        // A stripe of column blocks is stored row by row (Fig. 15b), so one burst sequence brings the
        // whole stripe, which waits on chip until the line buffer has taken its last column.
        specs.push_back({"image_stripe_buffer",
                         static_cast<std::uint64_t>(std::min(design.memory.block_columns, width)) * static_cast<std::uint64_t>(height),
                         pixel_bits, PartitionType::none, 1});
    const BestMatchDesign& bm = design.best_match;
    const unsigned census_word_bits = census_buffer_word_bits(design);
    if (bm.census_storage == CensusStorage::bram) specs.push_back(census_buffer_spec(design, slice_length));
    if (bm.census_storage == CensusStorage::lens_buffer) {
        // The reference micro-image and its n_T targets, each in its bounding square.
        const auto side = static_cast<std::uint64_t>(std::ceil(lattice.diameter_px())) + 1;
        specs.push_back({"lens_buffer", (target_count + 1) * side * side, census_word_bits,
                         PartitionType::none, 1});
    }
    if (bm.validity_lut_in_bram)
        // The lookup table of the pixels' validity (Section 5.5) holds BS2pp's classification: 0 for an
        // invalid pixel (Eq. 12), else its lens + 1. A 1-bit mask would not do: every candidate of the
        // search must tell the target's micro-image from its valid neighbours (and so must the census
        // window with census_neighbourhood: micro_image).
        specs.push_back({"validity_lut", static_cast<std::uint64_t>(width) * height,
                         lens_label_bits(lattice, width, height),
                         PartitionType::none, 1, true});
    // A pixel's best match as the depth stage takes it: the target's and the candidate's index. The
    // lens type a type's depth range needs is the reference pixel's, which the depth stage has from
    // its position (the validity LUT's lens), so it does not travel in the word.
    // Searched lens by lens, the matches reach the depth stage only when every lens is done
    // (best_match_stage::run_by_lens): the channel holds the frame's.
    const std::uint64_t match_words = bm.census_storage == CensusStorage::lens_buffer
                                          ? static_cast<std::uint64_t>(width) * static_cast<std::uint64_t>(height)
                                          : static_cast<std::uint64_t>(std::max(1, design.channel_depth_slices)) * length;
    specs.push_back({"match_channel", match_words,
                     match_word_bits(target_count, candidates_per_target), PartitionType::none, 1, !bm.validity_lut_in_bram});
    return specs;
}

platform::bram_array_params bram_params_of(const BufferSpec& spec) {
    platform::bram_array_params p;
    p.depth = spec.depth_words;
    p.width_bits = spec.width_bits;
    p.partition = to_platform(spec.partition);
    p.factor = spec.factor;
    return p;
}

std::uint64_t bram18k_of(const std::vector<BufferSpec>& specs) {
    std::uint64_t n = 0;
    for (const BufferSpec& s : specs) n += platform::bram18k_of(bram_params_of(s));
    return n;
}

}  // namespace plensim::plen
