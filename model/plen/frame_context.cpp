#include "model/plen/frame_context.h"

#include "model/plen/plen_buffers.h"

#include <algorithm>
#include <tuple>
#include <utility>

namespace plensim::plen {
namespace {

SearchPlan plan_for(const LensLattice& lattice, const Calibration& calibration, const AlgorithmParams& params) {
    // The search plan needs only the pitch and border (Eq. 15) and the lattice directions.
    MlaGeometry g;
    g.diameter_px = calibration.diameter_px;
    g.lens_border_px = calibration.lens_border_px;
    return make_search_plan(lattice, g, params);
}

// Slices before and after the reference slice that the candidates of the plan reach along the scan axis.
std::pair<int, int> scan_reach(const SearchPlan& plan, bool row_major) {
    int back = 0, forward = 0;
    for (const TargetPlan& tp : plan.targets)
        for (const Candidate& k : tp.candidates) {
            const int along = row_major ? k.dy : k.dx;
            forward = std::max(forward, along);
            back = std::max(back, -along);
        }
    return {back, forward};
}

// The design's `auto` choices for this camera and frame: C0 = the smallest multiple of the bank
// factor that holds the reach (`buffer_slices: auto`); the validity LUT in BRAM only when every
// buffer then fits `bram18k_budget` (`validity_lut_in_bram: auto`; 0 = no budget, keep it).
PlenDesign with_auto_choices_resolved(PlenDesign d, const LensLattice& lattice, const SearchPlan& plan, int w, int h,
                                      unsigned bram18k_budget) {
    BestMatchDesign& bm = d.best_match;
    const bool row_major = d.scan == ScanOrder::row_major;
    if (bm.buffer_slices_auto) {
        const auto [back, forward] = scan_reach(plan, row_major);
        bm.buffer_slices = smallest_census_buffer_slices(bm, back + forward + 1);
    }
    if (bm.validity_lut_auto) {
        bm.validity_lut_in_bram = true;
        const std::uint64_t with_lut = bram18k_of(buffer_specs(d, lattice, plan.targets.size(), w, h, row_major ? w : h));
        bm.validity_lut_in_bram = bram18k_budget == 0 || with_lut <= bram18k_budget;
    }
    return d;
}

}  // namespace

frame_context::frame_context(const PlenDesign& d, const OperatorLatencies& o, const Calibration& c, int w, int h,
                             unsigned bram18k_budget)
    : ops(o), calibration(c), width(w), height(h), lattice(c, w, h), plan(plan_for(lattice, c, d.algorithm)),
      design(with_auto_choices_resolved(d, lattice, plan, w, h, bram18k_budget)),
      clock(sc_core::sc_time(1.0 / d.clock_mhz, sc_core::SC_US)),
      schedule(derive_schedule(design, o, plan, d.scan == ScanOrder::row_major ? w : h)), image(w, h, 0), census(w, h, 0),
      matches{Plane<BestMatch>(w, h), Plane<PixelWork>(w, h)}, depth(w, h, 0.0f) {
    std::tie(census_reach_back, census_reach_forward) = scan_reach(plan, row_major());
    window_half = d.algorithm.census_window / 2;
    image_ready.assign(static_cast<std::size_t>(slice_count()), sc_core::SC_ZERO_TIME);
    census_ready.assign(static_cast<std::size_t>(slice_count()), sc_core::SC_ZERO_TIME);
}

}  // namespace plensim::plen
