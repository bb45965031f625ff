// Best-match computation: epipolar search, Hamming cost, early termination, work counters.
#include <catch2/catch.hpp>

#include <random>

#include "kernels/best_match.h"
#include "kernels/incremental_search.h"
#include "kernels/scenes.h"
#include "kernels/synth_camera.h"
#include "test_support.h"

using namespace plensim;

namespace {

struct Fixture {
    Calibration calibration;
    LensLattice lattice;
    MlaGeometry geometry;
    AlgorithmParams params;
    SearchPlan plan;
    Plane<CensusCode> census;

    Fixture(double diameter, double rotation, int w, int h, std::uint32_t seed)
        : calibration(test::make_calibration(diameter, rotation, 1.0)), lattice(calibration, w, h),
          geometry(compute_mla_geometry(lattice, calibration, w, h)) {
        params.match_threshold_bits = 2;
        plan = make_search_plan(lattice, geometry, params);
        census = Plane<CensusCode>(w, h, 0);
        std::mt19937 rng(seed);
        for (std::size_t p = 0; p < census.size(); ++p)
            if (geometry.valid.data[p]) census.data[p] = rng() & 0xFFFFFFu;   // random 24-bit codes
    }
};

// A rendered scene's geometry, plan and census codes at the default parameters.
struct RenderedFixture {
    RenderedScene scene;
    AlgorithmParams params;
    LensLattice lattice;
    MlaGeometry geometry;
    SearchPlan plan;
    Plane<CensusCode> census;

    explicit RenderedFixture(const std::string& name)
        : scene(render_scene(builtin_scene(name))), lattice(scene.calibration, scene.raw.width, scene.raw.height),
          geometry(compute_mla_geometry(lattice, scene.calibration, scene.raw.width, scene.raw.height)),
          plan(make_search_plan(lattice, geometry, params)), census(census_transform(scene.raw, geometry, CensusShape::of(params))) {}
};

// Every pixel's match and work counters from `search(x, y, match, work)` equal the per-pixel
// reference's; returns how many pixels searched beyond three distance groups.
template <typename Search>
std::size_t require_equal_to_reference(const Plane<CensusCode>& census, const MlaGeometry& g, const SearchPlan& plan,
                                       const AlgorithmParams& params, Search search) {
    std::size_t deep = 0;
    for (int y = 0; y < g.height; ++y)
        for (int x = 0; x < g.width; ++x) {
            BestMatch m, fm;
            PixelWork w, fw;
            best_match_pixel_reference(census, g, plan, params, x, y, m, w);
            search(x, y, fm, fw);
            REQUIRE(fm.target == m.target);
            REQUIRE(fm.candidate == m.candidate);
            REQUIRE(fm.cost == m.cost);
            REQUIRE(fw.targets_visited == w.targets_visited);
            REQUIRE(fw.targets_present == w.targets_present);
            REQUIRE(fw.candidates_compared == w.candidates_compared);
            REQUIRE(fw.groups_visited == w.groups_visited);
            REQUIRE(fw.stop == w.stop);
            if (w.groups_visited > 3) ++deep;
        }
    return deep;
}

}  // namespace

TEST_CASE("M = round(d_L - b_mu) candidates per target (Eq. 15)", "[best_match]") {
    const Fixture f(23.213624954224, 1.5707963, 200, 200, 1);
    CHECK(f.plan.candidates_per_target == 22);   // 23.21 - 1 = 22.21
    CHECK(f.plan.targets.size() == 18);
    CHECK(f.plan.targets[0].candidates.size() == 22);
}

TEST_CASE("Candidate k of the horizontal neighbour is the pixel D - k to the right", "[best_match]") {
    const Fixture f(20.0, 0.0, 160, 120, 1);
    // rotation 0: target (1,0) lies 20 px to the right; candidate k=6 is +14 px with disparity 6
    const Candidate& c = f.plan.targets[0].candidates[5];
    CHECK(c.dx == 14);
    CHECK(c.dy == 0);
    CHECK(c.disparity_px == Approx(6.0));
    CHECK(f.plan.targets[0].baseline_px == Approx(20.0));
}

TEST_CASE("A planted correspondence is found with its disparity", "[best_match]") {
    Fixture f(20.0, 0.0, 160, 120, 3);
    const LatticeCoord ref_lens = f.lattice.nearest_lens({50.0, 60.0});
    const Vec2 c = f.lattice.centre_px(ref_lens);
    const int x = int(std::lround(c.x)), y = int(std::lround(c.y));
    REQUIRE(f.geometry.valid.at(x, y));
    f.census.at(x + 14, y) = f.census.at(x, y);   // target 0, candidate k = 6
    BestMatch m;
    PixelWork w;
    best_match_pixel_reference(f.census, f.geometry, f.plan, f.params, x, y, m, w);
    CHECK(m.target == 0);
    CHECK(m.candidate == 5);
    CHECK(m.cost == 0);
}

TEST_CASE("No match beyond sqrt3 stops the search after the sqrt3 targets", "[best_match]") {
    Fixture f(20.0, 0.0, 160, 120, 3);
    const Vec2 c = f.lattice.centre_px(f.lattice.nearest_lens({50.0, 60.0}));
    const int x = int(std::lround(c.x)), y = int(std::lround(c.y));
    f.census.at(x + 14, y) = f.census.at(x, y);   // match at l_n = 1 only
    BestMatch m;
    PixelWork w;
    best_match_pixel_reference(f.census, f.geometry, f.plan, f.params, x, y, m, w);
    // groups l=1 and l=sqrt3 are always searched (2 + 2 targets), the sqrt3 group found nothing -> stop
    CHECK(w.groups_visited == 2);
    CHECK(w.targets_visited == 4);
    CHECK(w.stop == StopReason::no_match_at_shorter);
}

TEST_CASE("A match at sqrt3 lets the search continue to l_n = 2", "[best_match]") {
    Fixture f(20.0, 0.0, 160, 120, 3);
    const Vec2 c = f.lattice.centre_px(f.lattice.nearest_lens({50.0, 60.0}));
    const int x = int(std::lround(c.x)), y = int(std::lround(c.y));
    const Candidate& k3 = f.plan.targets[2].candidates[3];   // sqrt3 at -30 deg
    f.census.at(x + k3.dx, y + k3.dy) = f.census.at(x, y);
    BestMatch m;
    PixelWork w;
    best_match_pixel_reference(f.census, f.geometry, f.plan, f.params, x, y, m, w);
    CHECK(m.target == 2);
    CHECK(m.candidate == 3);
    CHECK(w.groups_visited == 3);   // 1, sqrt3, then 2 (which found nothing)
    CHECK(w.targets_visited == 6);
}

TEST_CASE("With only l_n = 1 always searched, no match there stops the search after its two targets", "[best_match]") {
    // always_searched_max_distance 1.5: the stricter reading of Section 5.2 ("when no match is found
    // at the shortest distance, search stops"); random codes at threshold 2 match nowhere.
    Fixture f(20.0, 0.0, 160, 120, 3);
    f.params.always_searched_max_distance = 1.5;
    const Vec2 c = f.lattice.centre_px(f.lattice.nearest_lens({50.0, 60.0}));
    const int x = int(std::lround(c.x)), y = int(std::lround(c.y));
    BestMatch m;
    PixelWork w;
    best_match_pixel_reference(f.census, f.geometry, f.plan, f.params, x, y, m, w);
    CHECK(w.groups_visited == 1);
    CHECK(w.targets_visited == 2);   // 0 and -60 degrees
    CHECK(w.stop == StopReason::no_match_at_shorter);
}

TEST_CASE("With only l_n = 1 always searched the fast search still equals the reference", "[best_match]") {
    RenderedFixture f("rotated_noninteger");
    f.params.always_searched_max_distance = 1.5;
    const BestMatchResult fast = best_match(f.census, f.geometry, f.plan, f.params);
    require_equal_to_reference(f.census, f.geometry, f.plan, f.params, [&](int x, int y, BestMatch& m, PixelWork& w) {
        m = fast.matches.at(x, y);
        w = fast.work.at(x, y);
    });
}

TEST_CASE("Invalid pixels are not searched", "[best_match]") {
    const Fixture f(20.0, 0.0, 160, 120, 3);
    BestMatch m;
    PixelWork w;
    int x = 0, y = 0;
    while (f.geometry.valid.at(x, y)) ++x;
    best_match_pixel_reference(f.census, f.geometry, f.plan, f.params, x, y, m, w);
    CHECK(m.target == -1);
    CHECK(w.targets_visited == 0);
    CHECK(w.stop == StopReason::invalid_pixel);
}

TEST_CASE("The row-wise search equals the per-pixel reference on a rotated non-integer lattice", "[best_match]") {
    Fixture f(17.3, 0.37, 151, 113, 11);
    f.params.match_threshold_bits = 9;   // random codes match often enough to exercise every group
    const BestMatchResult fast = best_match(f.census, f.geometry, f.plan, f.params);
    const std::size_t deep = require_equal_to_reference(f.census, f.geometry, f.plan, f.params,
                                                        [&](int x, int y, BestMatch& m, PixelWork& w) {
                                                            m = fast.matches.at(x, y);
                                                            w = fast.work.at(x, y);
                                                        });
    CHECK(deep > 0);
}

TEST_CASE("Results are bit-identical for 1 and 3 threads", "[best_match]") {
    Fixture f(17.3, 0.37, 151, 113, 5);
    f.params.match_threshold_bits = 9;
    const BestMatchResult one = best_match(f.census, f.geometry, f.plan, f.params);
    f.params.threads = 3;
    const BestMatchResult three = best_match(f.census, f.geometry, f.plan, f.params);
    REQUIRE(one.matches.size() == three.matches.size());
    for (std::size_t p = 0; p < one.matches.size(); ++p) {   // every field of the match and of the work
        const BestMatch &a = one.matches.data[p], &b = three.matches.data[p];
        REQUIRE((a.target == b.target && a.candidate == b.candidate && a.cost == b.cost));
        const PixelWork &u = one.work.data[p], &v = three.work.data[p];
        REQUIRE((u.targets_visited == v.targets_visited && u.targets_present == v.targets_present &&
                 u.candidates_compared == v.candidates_compared && u.groups_visited == v.groups_visited && u.stop == v.stop));
    }
}

TEST_CASE("Equal costs at two baselines go to the shorter one", "[best_match]") {
    Fixture f(20.0, 0.0, 160, 120, 3);
    const Vec2 c = f.lattice.centre_px(f.lattice.nearest_lens({50.0, 60.0}));
    const int x = int(std::lround(c.x)), y = int(std::lround(c.y));
    f.census.at(x + 14, y) = f.census.at(x, y);               // target 0 (l = 1), cost 0
    const Candidate& k3 = f.plan.targets[2].candidates[3];   // target 2 (l = sqrt3), cost 0
    f.census.at(x + k3.dx, y + k3.dy) = f.census.at(x, y);
    BestMatch m;
    PixelWork w;
    best_match_pixel_reference(f.census, f.geometry, f.plan, f.params, x, y, m, w);
    CHECK(m.target == 0);
    CHECK(m.cost == 0);
}

TEST_CASE("The slice-by-slice search equals the per-pixel reference, counters included", "[best_match]") {
    Fixture f(17.3, 0.37, 151, 113, 13);
    f.params.match_threshold_bits = 9;
    IncrementalSearch inc(f.geometry, f.plan, f.params);
    for (int y = 0; y < 113; ++y)
        for (int x = 0; x < 151; ++x) inc.set_code(x, y, f.census.at(x, y));
    CHECK(require_equal_to_reference(f.census, f.geometry, f.plan, f.params,
                                     [&](int x, int y, BestMatch& m, PixelWork& w) { inc.search(x, y, m, w); }) > 0);
}

TEST_CASE("At the default threshold the fast search equals the reference on a rendered scene", "[best_match]") {
    // The default threshold (4) takes the packed 8-bit path of best_match(); the tests above use 9.
    RenderedFixture f("rotated_noninteger");
    AlgorithmParams& p = f.params;
    const MlaGeometry& g = f.geometry;
    const SearchPlan& plan = f.plan;
    const Plane<CensusCode>& census = f.census;
    for (int threads : {1, 2}) {
        p.threads = threads;
        const BestMatchResult fast = best_match(census, g, plan, p);
        require_equal_to_reference(census, g, plan, p, [&](int x, int y, BestMatch& m, PixelWork& w) {
            m = fast.matches.at(x, y);
            w = fast.work.at(x, y);
        });
    }
}

TEST_CASE("The slice search, fed one slice at a time, equals the per-pixel reference", "[best_match]") {
    // As the SystemC best-match stage drives it: slice s is searched as soon as the slices it reads
    // (s + reach_slices()) are set, before the later slices exist. Rows, and columns (the transposed
    // frame), at the packed (4) and unpacked (9) thresholds.
    const RenderedScene sc = render_scene(builtin_scene("rotated_noninteger"));
    for (SliceAxis axis : {SliceAxis::rows, SliceAxis::columns})
        for (int threshold : {4, 9}) {
            AlgorithmParams p;
            p.match_threshold_bits = threshold;
            const LensLattice lattice(sc.calibration, sc.raw.width, sc.raw.height);
            const MlaGeometry g = compute_mla_geometry(lattice, sc.calibration, sc.raw.width, sc.raw.height);
            const SearchPlan plan = make_search_plan(lattice, g, p);
            const Plane<CensusCode> census = census_transform(sc.raw, g, CensusShape::of(p));
            SliceSearch search(g, plan, p, axis);
            REQUIRE(search.usable());
            const bool rows = axis == SliceAxis::rows;
            const int slices = rows ? g.height : g.width, length = rows ? g.width : g.height;
            BestMatchResult out{Plane<BestMatch>(g.width, g.height), Plane<PixelWork>(g.width, g.height)};
            std::vector<CensusCode> codes(static_cast<std::size_t>(length));
            int set = 0;
            for (int s = 0; s < slices; ++s) {
                for (; set < std::min(slices, s + search.reach_slices() + 1); ++set) {
                    for (int i = 0; i < length; ++i) codes[static_cast<std::size_t>(i)] = rows ? census.at(i, set) : census.at(set, i);
                    search.set_slice(set, codes.data());
                }
                search.search_slices(s, s + 1, out);
            }
            require_equal_to_reference(census, g, plan, p, [&](int x, int y, BestMatch& m, PixelWork& w) {
                m = out.matches.at(x, y);
                w = out.work.at(x, y);
            });
        }
}

TEST_CASE("The slice search equals the reference on tiny and odd-sized frames, both axes", "[best_match]") {
    // Frames narrower than one 64-lane block, one pixel high, wider than tall, with random codes.
    int searched = 0;
    for (const auto& [w, h] : std::vector<std::pair<int, int>>{{1, 1}, {7, 3}, {65, 20}, {20, 65}, {130, 9}}) {
        Fixture f(11.7, 0.9, w, h, static_cast<std::uint32_t>(w * 1000 + h));
        f.params.match_threshold_bits = 4;
        for (SliceAxis axis : {SliceAxis::rows, SliceAxis::columns}) {
            SliceSearch search(f.geometry, f.plan, f.params, axis);
            if (!search.usable()) continue;   // tiny frames may fail the label proof: the stage then searches per pixel
            ++searched;
            const bool rows = axis == SliceAxis::rows;
            const int slices = rows ? h : w, length = rows ? w : h;
            BestMatchResult out{Plane<BestMatch>(w, h), Plane<PixelWork>(w, h)};
            std::vector<CensusCode> codes(static_cast<std::size_t>(length));
            for (int s = 0; s < slices; ++s) {
                for (int i = 0; i < length; ++i) codes[static_cast<std::size_t>(i)] = rows ? f.census.at(i, s) : f.census.at(s, i);
                search.set_slice(s, codes.data());
            }
            search.search_slices(0, slices, out);
            require_equal_to_reference(f.census, f.geometry, f.plan, f.params, [&](int x, int y, BestMatch& m, PixelWork& wk) {
                m = out.matches.at(x, y);
                wk = out.work.at(x, y);
            });
        }
    }
    CHECK(searched == 10);   // 5 frames x 2 axes: none of these is too small for the fast path
}

TEST_CASE("Across the packed / unpacked threshold boundary and census windows the fast search equals the reference", "[best_match]") {
    // Thresholds 0 and 6 take the packed 8-bit path (cost and k in one byte), 7 the unpacked one; 3x3
    // codes fill one byte plane. Rendered codes (not random ones) give matches into the deeper groups.
    const RenderedScene s = render_scene(builtin_scene("rotated_noninteger"));
    const LensLattice lattice(s.calibration, s.raw.width, s.raw.height);
    const MlaGeometry g = compute_mla_geometry(lattice, s.calibration, s.raw.width, s.raw.height);
    for (int window : {3, 5})
        for (int threshold : {0, 6, 7}) {
            AlgorithmParams p;
            p.census_window = window;
            p.match_threshold_bits = threshold;
            const SearchPlan plan = make_search_plan(lattice, g, p);
            const Plane<CensusCode> census = census_transform(s.raw, g, CensusShape::of(p));
            const BestMatchResult fast = best_match(census, g, plan, p);
            const std::size_t deep = require_equal_to_reference(census, g, plan, p, [&](int x, int y, BestMatch& m, PixelWork& w) {
                m = fast.matches.at(x, y);
                w = fast.work.at(x, y);
            });
            if (threshold > 0) CHECK(deep > 0);
        }
}

TEST_CASE("On the benchmark scene the fast search equals the reference, rows and columns", "[best_match]") {
    // r5_default at the default parameters is what bench_kernels measures: the AVX-512 passes (first
    // pass sets up the lanes, last pass folds) and the vectorised result writes on every row, and on
    // every column of the transposed frame through SliceSearch.
    const RenderedFixture f("r5_default");
    const AlgorithmParams& p = f.params;
    const MlaGeometry& g = f.geometry;
    const SearchPlan& plan = f.plan;
    const Plane<CensusCode>& census = f.census;
    const BestMatchResult fast = best_match(census, g, plan, p);
    const std::size_t deep = require_equal_to_reference(census, g, plan, p, [&](int x, int y, BestMatch& m, PixelWork& w) {
        m = fast.matches.at(x, y);
        w = fast.work.at(x, y);
    });
    CHECK(deep > 0);
    SliceSearch columns(g, plan, p, SliceAxis::columns);
    REQUIRE(columns.usable());
    std::vector<CensusCode> codes(static_cast<std::size_t>(g.height));
    for (int c = 0; c < g.width; ++c) {
        for (int i = 0; i < g.height; ++i) codes[static_cast<std::size_t>(i)] = census.at(c, i);
        columns.set_slice(c, codes.data());
    }
    BestMatchResult by_columns{Plane<BestMatch>(g.width, g.height), Plane<PixelWork>(g.width, g.height)};
    columns.search_slices(0, g.width, by_columns);
    for (std::size_t i = 0; i < fast.matches.size(); ++i) {
        REQUIRE(by_columns.matches.data[i].target == fast.matches.data[i].target);
        REQUIRE(by_columns.matches.data[i].candidate == fast.matches.data[i].candidate);
        REQUIRE(by_columns.matches.data[i].cost == fast.matches.data[i].cost);
        REQUIRE(by_columns.work.data[i].candidates_compared == fast.work.data[i].candidates_compared);
        REQUIRE(by_columns.work.data[i].targets_present == fast.work.data[i].targets_present);
        REQUIRE(by_columns.work.data[i].groups_visited == fast.work.data[i].groups_visited);
        REQUIRE(by_columns.work.data[i].stop == fast.work.data[i].stop);
    }
}

TEST_CASE("Far targets (l_max 8) bring a lens of the target's label within reach: the fast search is refused", "[best_match]") {
    // Labels repeat every 15 lattice steps. With targets up to 8 lenses away, a reference lens's
    // candidates reach about 9 d (105 px at d = 11.7), while the lens with its target's label 15 steps
    // beyond the target is only about 7 d from it (about 6 d box to box, 50 px in x or y): the label
    // proof must see the possible confusion and leave the frame to the general search.
    Fixture f(11.7, 0.0, 320, 240, 3);
    f.params.l_max = 8.0;
    f.plan = make_search_plan(f.lattice, f.geometry, f.params);
    CHECK_FALSE(SliceSearch(f.geometry, f.plan, f.params, SliceAxis::rows).usable());
    const BestMatchResult r = best_match(f.census, f.geometry, f.plan, f.params);
    require_equal_to_reference(f.census, f.geometry, f.plan, f.params, [&](int x, int y, BestMatch& m, PixelWork& w) {
        m = r.matches.at(x, y);
        w = r.work.at(x, y);
    });
}

TEST_CASE("On a frame of 786 000 2-px lenses the label proof admits the fast search", "[best_match]") {
    // 2048 x 1536 px of 2-px lenses: the default reach (l_max 4, about 10 px) stays far below the
    // 15-step label period (30 px), so the fast path is usable. (The proof looks only at the lenses
    // near the target that share its label; comparing all pairs of one label took about a minute.)
    Fixture f(2.0, 0.1, 2048, 1536, 9);
    REQUIRE(f.geometry.lenses.size() > 700000);
    CHECK(SliceSearch(f.geometry, f.plan, f.params, SliceAxis::rows).usable());
}
