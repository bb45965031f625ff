#include "model/plen/frame_context.h"

#include <algorithm>

namespace plensim::plen {
namespace {

SearchPlan plan_for(const LensLattice& lattice, const Calibration& calibration, const AlgorithmParams& params) {
    // The search plan needs only the pitch and border (Eq. 15) and the lattice directions.
    MlaGeometry g;
    g.diameter_px = calibration.diameter_px;
    g.lens_border_px = calibration.lens_border_px;
    return make_search_plan(lattice, g, params);
}

}  // namespace

frame_context::frame_context(const PlenDesign& d, const OperatorLatencies& o, const Calibration& c, int w, int h)
    : design(d), ops(o), calibration(c), width(w), height(h),
      clock(sc_core::sc_time(1.0 / d.clock_mhz, sc_core::SC_US)), lattice(c, w, h),
      plan(plan_for(lattice, c, d.algorithm)),
      schedule(derive_schedule(d, o, plan, d.scan == ScanOrder::row_major ? w : h)),
      image(w, h, 0), census(w, h, 0),
      matches{Plane<BestMatch>(w, h), Plane<PixelWork>(w, h)}, depth(w, h, 0.0f) {
    for (const TargetPlan& tp : plan.targets)
        for (const Candidate& k : tp.candidates) {
            const int along = row_major() ? k.dy : k.dx;
            census_reach_forward = std::max(census_reach_forward, along);
            census_reach_back = std::max(census_reach_back, -along);
        }
    window_half = d.algorithm.census_window / 2;
    image_ready.assign(static_cast<std::size_t>(slice_count()), sc_core::SC_ZERO_TIME);
    census_ready.assign(static_cast<std::size_t>(slice_count()), sc_core::SC_ZERO_TIME);
}

}  // namespace plensim::plen
