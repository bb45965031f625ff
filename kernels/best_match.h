#pragma once
// Best-match computation (Section 4, 5.2-5.3): epipolar search of each valid reference
// pixel in its target micro-images with the Hamming cost, with the early-termination rule.
#include <cstdint>
#include <memory>
#include <vector>

#include "kernels/census.h"
#include "kernels/lattice.h"
#include "kernels/params.h"
#include "kernels/targets.h"

namespace plensim {

// One candidate disparity of one target: a fixed integer pixel offset shared by every
// reference pixel (the lattice is uniform), and the disparity it represents.
struct Candidate {
    int dx = 0;                  // target pixel = reference pixel + (dx, dy)
    int dy = 0;
    double disparity_px = 0.0;   // Delta d = (D_t - (dx,dy)) . u_t, along the baseline
};

struct TargetPlan {
    Target target;
    double baseline_px = 0.0;    // b = l_n * d_L (Eq. 10)
    std::vector<Candidate> candidates;   // M of them (Eq. 15)
};

struct SearchPlan {
    int candidates_per_target = 0;   // M = round(d_L - b_mu), Eq. 15
    std::vector<TargetPlan> targets;
    std::vector<int> group_first_target;  // index of the first target of each distance group (+ end)
    int max_offset_px = 0;           // largest |dx| or |dy| of any candidate
};

SearchPlan make_search_plan(const LensLattice& lattice, const MlaGeometry& geometry, const AlgorithmParams& params);

enum class StopReason : std::uint8_t {
    invalid_pixel = 0,          // not a valid pixel (Eq. 12): not searched
    no_match_at_shorter = 1,    // Section 5.2: a distance group found no match, longer ones skipped
    all_targets_searched = 2,   // every target up to l_max was searched
};

// Exact work counters of one reference pixel, used as data-dependent trip counts.
struct PixelWork {
    std::uint8_t targets_visited = 0;       // targets whose distance group was reached
    std::uint8_t targets_present = 0;       // of those, targets whose lens exists in the image
    std::uint16_t candidates_compared = 0;  // Hamming distances computed (valid target pixels)
    std::uint8_t groups_visited = 0;
    StopReason stop = StopReason::invalid_pixel;
};

struct BestMatch {
    std::int16_t target = -1;           // index into plan.targets, -1 = no match
    std::int16_t candidate = -1;        // index into its candidates
    std::uint8_t cost = 255;            // Hamming distance
};

struct BestMatchResult {
    Plane<BestMatch> matches;
    Plane<PixelWork> work;
};

// Row range [y_begin, y_end) of the full search; rows are independent.
void best_match_rows(const Plane<CensusCode>& census, const MlaGeometry& geometry, const SearchPlan& plan,
                     const AlgorithmParams& params, int y_begin, int y_end, BestMatchResult& out);

BestMatchResult best_match(const Plane<CensusCode>& census, const MlaGeometry& geometry, const SearchPlan& plan,
                           const AlgorithmParams& params);

// The fast search for codes that arrive slice by slice (the SystemC best-match stage): the frame's
// geometry part is built once, then each slice's codes are set as they are produced and a slice is
// searched once the slices it reads are set. Slices are rows, or columns for a column-major scan
// (searched as the rows of the transposed frame, which gives the same per-pixel results). Same
// results and counters as best_match. Frames outside the fast path's limits (codes wider than 24
// bits, label conflicts, see best_match.cpp) are not usable; use IncrementalSearch for them.
class SliceSearch {
public:
    SliceSearch(const MlaGeometry& geometry, const SearchPlan& plan, const AlgorithmParams& params, SliceAxis axis);
    ~SliceSearch();
    SliceSearch(const SliceSearch&) = delete;
    SliceSearch& operator=(const SliceSearch&) = delete;

    [[nodiscard]] bool usable() const;
    // Slices before and after slice s whose codes the search of slice s reads (the largest candidate
    // offset along the scan axis).
    [[nodiscard]] int reach_slices() const;
    // The codes of slice s in scan order: a row left to right, or a column top to bottom.
    void set_slice(int s, const CensusCode* codes);
    // Slices [s_begin, s_end) into `out` (frame-sized, image orientation); the slices s + d their
    // candidates read (|d| <= reach_slices(), inside the frame) must have been set. Only usable().
    // `threads` > 1 splits the slices over that many threads (slices are independent: same results).
    void search_slices(int s_begin, int s_end, BestMatchResult& out, int threads = 1);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// Search of one pixel, straightforward; the reference the fast path is tested against.
void best_match_pixel_reference(const Plane<CensusCode>& census, const MlaGeometry& geometry, const SearchPlan& plan,
                                const AlgorithmParams& params, int x, int y, BestMatch& match, PixelWork& work);

}  // namespace plensim
