#pragma once
// The best-match search of one reference pixel at a time, on census codes that arrive slice by
// slice (the SystemC best-match stage). Same results and work counters as
// best_match_pixel_reference, without its bounds checks and lattice lookups: padded planes and a
// per-lens table of target lenses, built once per frame geometry.
#include <cstdint>
#include <vector>

#include "kernels/best_match.h"

namespace plensim {

class IncrementalSearch {
public:
    IncrementalSearch(const MlaGeometry& geometry, const SearchPlan& plan, const AlgorithmParams& params);

    void set_code(int x, int y, CensusCode code) { census_[at(x, y)] = code; }
    // The codes this pixel's search reads must have been set.
    void search(int x, int y, BestMatch& match, PixelWork& work) const;

private:
    [[nodiscard]] std::size_t at(int x, int y) const {
        return static_cast<std::size_t>(y + pad_) * padded_width_ + static_cast<std::size_t>(x + pad_);
    }

    const SearchPlan& plan_;
    const AlgorithmParams params_;
    int pad_ = 0;
    std::size_t padded_width_ = 0;
    std::vector<CensusCode> census_;
    std::vector<std::int32_t> key_;            // lens index of a valid pixel, -1 otherwise (and in the padding)
    std::vector<std::int32_t> target_lens_;    // [lens * n_targets + t], -2 when the target lens is absent
    std::vector<std::ptrdiff_t> offsets_;      // [t * M + k] linear offset of candidate k of target t
    std::vector<bool> group_always_;           // per distance group: searched whatever came before
};

}  // namespace plensim
