// The whole golden model (kernels/golden.h) on rendered scenes: determinism, thread
// independence, fixed vs float arithmetic, work-counter consistency, fast search == reference.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "kernels/errors.h"
#include "kernels/functional_cache.h"
#include "kernels/golden.h"
#include "kernels/image_io.h"
#include "kernels/report_json.h"
#include "kernels/scenes.h"
#include "kernels/synth_camera.h"

using namespace plensim;

namespace {

const RenderedScene& rendered(const std::string& name) {
    static std::map<std::string, RenderedScene> cache;
    auto it = cache.find(name);
    if (it == cache.end()) it = cache.emplace(name, render_scene(builtin_scene(name))).first;
    return it->second;
}

bool same_work(const PixelWork& a, const PixelWork& b) {
    return a.targets_visited == b.targets_visited && a.targets_present == b.targets_present &&
           a.candidates_compared == b.candidates_compared && a.groups_visited == b.groups_visited && a.stop == b.stop;
}

bool same_match(const BestMatch& a, const BestMatch& b) {
    return a.target == b.target && a.candidate == b.candidate && a.cost == b.cost;
}

std::size_t count_work_differences(const Plane<PixelWork>& a, const Plane<PixelWork>& b) {
    REQUIRE(a.size() == b.size());
    std::size_t n = 0;
    for (std::size_t p = 0; p < a.size(); ++p) n += !same_work(a.data[p], b.data[p]);
    return n;
}

std::size_t count_match_differences(const Plane<BestMatch>& a, const Plane<BestMatch>& b) {
    REQUIRE(a.size() == b.size());
    std::size_t n = 0;
    for (std::size_t p = 0; p < a.size(); ++p) n += !same_match(a.data[p], b.data[p]);
    return n;
}

AlgorithmParams fixed_q8_8() {
    AlgorithmParams p;
    p.arithmetic = DepthArithmetic::fixed_point;
    p.fixed_point = {8, 8};
    return p;
}

// Quantisation bound of unsigned Q(I.F) against the exact b / Delta d, derived from the rules of
// docs/algorithm.md ("b and Delta d rounded to nearest 2^-F, the quotient truncated"): with
// eps = 2^-F, b' = b + beta, d' = Delta d + delta, |beta|, |delta| <= eps/2,
//   b'/d' - b/Delta d = (beta - v delta) / d'  =>  |b'/d' - v| <= (eps/2)(1 + v) / (Delta d - eps/2),
// and truncation takes off less than eps more. float32 (one rounding of b, of Delta d and of the
// quotient) is within 3 * 2^-24 relative of v; 2^-21 relative covers it with margin.
// Not valid when the quotient saturates (v >= 2^I - eps).
double fixed_vs_float_bound(double baseline_px, double disparity_px, FixedPointFormat f) {
    const double eps = std::ldexp(1.0, -f.fraction_bits);
    const double v = baseline_px / disparity_px;
    return eps + 0.5 * eps * (1.0 + v) / (disparity_px - 0.5 * eps) + v * std::ldexp(1.0, -21);
}

}  // namespace

TEST_CASE("Two runs of the golden model on a rendered scene give identical depth maps and work", "[golden]") {
    const RenderedScene& s = rendered("rotated_noninteger");
    const AlgorithmParams params;
    const GoldenResult a = run_golden_model(s.raw, s.calibration, params);
    const GoldenResult b = run_golden_model(s.raw, s.calibration, params);
    REQUIRE(a.depth.size() == s.raw.size());
    CHECK(a.depth == b.depth);   // bit-identical floats
    CHECK(a.census == b.census);
    CHECK(count_match_differences(a.matches.matches, b.matches.matches) == 0);
    CHECK(count_work_differences(a.matches.work, b.matches.work) == 0);
}

TEST_CASE("Golden model results are bit-identical for 1, 2 and 3 threads", "[golden]") {
    // 3 threads split the 480 rows unevenly around the micro-image rows; any split must agree.
    const RenderedScene& s = rendered("rotated_noninteger");
    AlgorithmParams params;
    params.threads = 1;
    const GoldenResult one = run_golden_model(s.raw, s.calibration, params);
    for (int threads : {2, 3}) {
        INFO("threads = " << threads);
        params.threads = threads;
        const GoldenResult r = run_golden_model(s.raw, s.calibration, params);
        CHECK(r.depth == one.depth);
        CHECK(count_match_differences(r.matches.matches, one.matches.matches) == 0);
        CHECK(count_work_differences(r.matches.work, one.matches.work) == 0);
    }
}

TEST_CASE("A camera's GoldenModel gives the stages' results frame after frame into reused planes", "[golden]") {
    // Two different frames of one camera: the rendered scene and a copy with every pixel changed. The
    // second frame reuses the first one's planes, so every pixel of them must be rewritten. Expected:
    // the per-pixel census definition, then best_match and evaluate_depth called on their own.
    const RenderedScene& s = rendered("rotated_noninteger");
    GreyImage other = s.raw;
    for (std::size_t p = 0; p < other.size(); ++p) other.data[p] = static_cast<std::uint8_t>(255 - other.data[p] / 2 - p % 7);
    for (int threads : {1, 2}) {
        INFO("threads = " << threads);
        AlgorithmParams params;
        params.threads = threads;
        GoldenModel model(s.calibration, s.raw.width, s.raw.height, params);
        const MlaGeometry& g = model.geometry();
        GoldenFrame frame;
        for (const GreyImage* image : {&s.raw, static_cast<const GreyImage*>(&other)}) {
            model.run(*image, frame);
            std::size_t census_diff = 0;
            for (int y = 0; y < g.height; ++y)
                for (int x = 0; x < g.width; ++x)
                    census_diff += frame.census.at(x, y) != census_at(*image, g, CensusShape::of(params), x, y);
            CHECK(census_diff == 0);
            const BestMatchResult matches = best_match(frame.census, g, model.plan(), params);
            CHECK(count_match_differences(frame.matches.matches, matches.matches) == 0);
            CHECK(count_work_differences(frame.matches.work, matches.work) == 0);
            CHECK(frame.depth == evaluate_depth(matches, model.plan(), g, s.calibration, params));
        }
    }
}

TEST_CASE("A camera's GoldenModel refuses a frame of another size", "[golden]") {
    const RenderedScene& s = rendered("small");
    GoldenModel model(s.calibration, s.raw.width, s.raw.height, AlgorithmParams{});
    GoldenFrame frame;
    CHECK_THROWS_AS(model.run(GreyImage(s.raw.width + 1, s.raw.height), frame), InputError);
}

TEST_CASE("Q8.8 and float32 select the same best matches on the small scene", "[golden]") {
    // The arithmetic only enters depth evaluation (Eq. 3), after the search.
    const RenderedScene& s = rendered("small");
    const GoldenResult flt = run_golden_model(s.raw, s.calibration, AlgorithmParams{});
    const GoldenResult fix = run_golden_model(s.raw, s.calibration, fixed_q8_8());
    CHECK(count_match_differences(flt.matches.matches, fix.matches.matches) == 0);
    CHECK(count_work_differences(flt.matches.work, fix.matches.work) == 0);
}

TEST_CASE("Q8.8 and float32 estimate the same pixels on the small scene", "[golden]") {
    // Given the same matches, a pixel is estimated iff v >= min_virtual_depth (1.0), so the two can
    // differ only where v lies within the quantisation bound of 1.0. The smallest v any candidate of
    // the plan represents, min over targets and k of b / Delta d, is b = d_L = 17.3 over the largest
    // disparity of the l_n = 1 targets (about M = 16): far above 1 + bound, so no pixel can differ.
    const RenderedScene& s = rendered("small");
    const AlgorithmParams float_params;
    const GoldenResult flt = run_golden_model(s.raw, s.calibration, float_params);
    const GoldenResult fix = run_golden_model(s.raw, s.calibration, fixed_q8_8());

    double smallest_v = 1e9;
    for (const TargetPlan& tp : flt.plan.targets)
        for (const Candidate& c : tp.candidates) smallest_v = std::min(smallest_v, tp.baseline_px / c.disparity_px);
    INFO("smallest representable v = " << smallest_v);
    REQUIRE(smallest_v > float_params.min_virtual_depth + 0.01);

    std::size_t estimated_float = 0, estimated_fixed = 0, differ = 0;
    for (std::size_t p = 0; p < flt.depth.size(); ++p) {
        const bool a = flt.depth.data[p] > 0.0f, b = fix.depth.data[p] > 0.0f;
        estimated_float += a;
        estimated_fixed += b;
        differ += a != b;
    }
    CHECK(estimated_float > 0);
    CHECK(estimated_fixed == estimated_float);
    CHECK(differ == 0);   // measured 2026-12-12: 0 of 8927 estimates differ
}

TEST_CASE("Q8.8 depth differs from float32 by at most the quantisation bound on the small scene", "[golden]") {
    const RenderedScene& s = rendered("small");
    const GoldenResult flt = run_golden_model(s.raw, s.calibration, AlgorithmParams{});
    const AlgorithmParams fixed = fixed_q8_8();
    const GoldenResult fix = run_golden_model(s.raw, s.calibration, fixed);
    const double saturation = 256.0 - 1.0 / 256.0;   // 2^I - 2^-F for Q8.8

    std::size_t compared = 0, violations = 0, not_exact = 0, off_grid = 0;
    double worst_excess = -1e9, largest_diff = 0.0;
    for (std::size_t p = 0; p < flt.depth.size(); ++p) {
        const float vf = flt.depth.data[p], vq = fix.depth.data[p];
        if (vf <= 0.0f || vq <= 0.0f) continue;
        const BestMatch& m = flt.matches.matches.data[p];
        REQUIRE(m.target >= 0);
        const TargetPlan& tp = flt.plan.targets[static_cast<std::size_t>(m.target)];
        const Candidate& c = tp.candidates[static_cast<std::size_t>(m.candidate)];
        const double bound = fixed_vs_float_bound(tp.baseline_px, c.disparity_px, fixed.fixed_point);
        REQUIRE(tp.baseline_px / c.disparity_px + bound < saturation);   // no saturation on this scene
        const double diff = std::abs(static_cast<double>(vq) - static_cast<double>(vf));
        ++compared;
        not_exact += diff > 0.0;
        largest_diff = std::max(largest_diff, diff);
        worst_excess = std::max(worst_excess, diff - bound);
        violations += diff > bound;
        const double scaled = static_cast<double>(vq) * 256.0;
        off_grid += scaled != std::floor(scaled);   // Q8.8 values are multiples of 2^-8
    }
    INFO("compared " << compared << ", not exact " << not_exact << ", largest |v_fixed - v_float| " << largest_diff
                     << ", worst (diff - bound) " << worst_excess);
    CHECK(compared > 0);
    CHECK(violations == 0);
    CHECK(off_grid == 0);
    CHECK(not_exact > 0);   // the formats really differ (a bound that is never approached proves little)
}

TEST_CASE("Work counters on a rendered scene: at most 18 targets, candidates <= present targets x M", "[golden]") {
    // n_T = 18 for l_max = 4 (docs/algorithm.md, targets); M = round(d_L - b_mu) candidates per target.
    const RenderedScene& s = rendered("r5_default");
    const GoldenResult r = run_golden_model(s.raw, s.calibration, AlgorithmParams{});
    REQUIRE(r.plan.targets.size() == 18);
    const int m = r.plan.candidates_per_target;
    REQUIRE(m == 22);   // R5: round(23.21 - 1)
    std::size_t searched = 0, bad_targets = 0, bad_present = 0, bad_candidates = 0;
    for (const PixelWork& w : r.matches.work.data) {
        if (w.stop == StopReason::invalid_pixel) continue;
        ++searched;
        bad_targets += w.targets_visited > 18;
        bad_present += w.targets_present > w.targets_visited;
        bad_candidates += w.candidates_compared > w.targets_present * m;
    }
    CHECK(searched == r.geometry.valid_pixel_count());
    CHECK(bad_targets == 0);
    CHECK(bad_present == 0);
    CHECK(bad_candidates == 0);
}

TEST_CASE("Work counters on a rendered scene: invalid pixels have zero work and no match", "[golden]") {
    const RenderedScene& s = rendered("r5_default");
    const GoldenResult r = run_golden_model(s.raw, s.calibration, AlgorithmParams{});
    std::size_t invalid = 0, with_work = 0, wrong_stop = 0, with_match = 0, with_depth = 0;
    for (std::size_t p = 0; p < r.matches.work.size(); ++p) {
        if (r.geometry.valid.data[p]) continue;
        ++invalid;
        const PixelWork& w = r.matches.work.data[p];
        with_work += w.targets_visited != 0 || w.targets_present != 0 || w.candidates_compared != 0 || w.groups_visited != 0;
        wrong_stop += w.stop != StopReason::invalid_pixel;
        with_match += r.matches.matches.data[p].target >= 0;
        with_depth += r.depth.data[p] != 0.0f;
    }
    CHECK(invalid > 0);
    CHECK(with_work == 0);
    CHECK(wrong_stop == 0);
    CHECK(with_match == 0);
    CHECK(with_depth == 0);
}

TEST_CASE("Work counters on a rendered scene: stop reasons add up and agree with the groups visited", "[golden]") {
    // invalid_pixel exactly on the non-valid pixels; a searched pixel stops early iff it visited fewer
    // than all distance groups, never before the always-searched ones (l_n <= 1.75: groups 1 and sqrt3),
    // and its targets_visited is the trip count of the groups it reached.
    const RenderedScene& s = rendered("r5_default");
    const AlgorithmParams params;
    const GoldenResult r = run_golden_model(s.raw, s.calibration, params);
    const int groups = static_cast<int>(r.plan.group_first_target.size()) - 1;
    REQUIRE(groups == 8);   // l_n in {1, sqrt3, 2, sqrt7, 3, sqrt12, sqrt13, 4}
    std::array<std::size_t, 3> stops{0, 0, 0};
    std::size_t bad_groups = 0, bad_trip_count = 0, too_early = 0;
    for (const PixelWork& w : r.matches.work.data) {
        const auto reason = static_cast<std::size_t>(w.stop);
        REQUIRE(reason < stops.size());
        ++stops[reason];
        if (w.stop == StopReason::invalid_pixel) continue;
        if (w.stop == StopReason::all_targets_searched) bad_groups += w.groups_visited != groups;
        if (w.stop == StopReason::no_match_at_shorter) bad_groups += w.groups_visited >= groups;
        too_early += w.groups_visited < 2;
        if (w.groups_visited <= groups)
            bad_trip_count += w.targets_visited != r.plan.group_first_target[w.groups_visited];
    }
    const std::size_t valid = r.geometry.valid_pixel_count();
    CHECK(stops[0] + stops[1] + stops[2] == r.matches.work.size());
    CHECK(stops[static_cast<std::size_t>(StopReason::invalid_pixel)] == r.matches.work.size() - valid);
    CHECK(stops[1] + stops[2] == valid);
    CHECK(stops[1] > 0);   // early termination happens on this scene ...
    CHECK(stops[2] > 0);   // ... and so does a full search
    CHECK(bad_groups == 0);
    CHECK(too_early == 0);
    CHECK(bad_trip_count == 0);

    // The JSON report (summary.json "work") counts the same stop reasons.
    const nlohmann::json j = work_to_json(r.matches.work);
    CHECK(j["stop_reasons"]["invalid_pixel"].get<std::size_t>() == stops[0]);
    CHECK(j["stop_reasons"]["no_match_at_shorter"].get<std::size_t>() == stops[1]);
    CHECK(j["stop_reasons"]["all_targets_searched"].get<std::size_t>() == stops[2]);
    CHECK(j["pixels_searched"].get<std::size_t>() == valid);
}

TEST_CASE("The fast search equals best_match_pixel_reference on every pixel of a rendered scene", "[golden]") {
    // rotated_noninteger: non-integer pitch, rotated lattice, shifted type phase (docs/synthetic-camera.md).
    const RenderedScene& s = rendered("rotated_noninteger");
    AlgorithmParams params;
    params.threads = 2;
    const GoldenResult r = run_golden_model(s.raw, s.calibration, params);
    std::size_t match_diff = 0, work_diff = 0, matched = 0;
    for (int y = 0; y < r.census.height; ++y)
        for (int x = 0; x < r.census.width; ++x) {
            BestMatch m;
            PixelWork w;
            best_match_pixel_reference(r.census, r.geometry, r.plan, params, x, y, m, w);
            match_diff += !same_match(m, r.matches.matches.at(x, y));
            work_diff += !same_work(w, r.matches.work.at(x, y));
            matched += m.target >= 0;
        }
    CHECK(matched > 0);
    CHECK(match_diff == 0);
    CHECK(work_diff == 0);
}

// The small scene's golden results, its functional key and a cache directory of its own
// (removed at the end of the test).
namespace {
struct CachedSmallScene {
    RenderedScene s = render_scene(builtin_scene("small"));
    AlgorithmParams p;
    GoldenResult g = run_golden_model(s.raw, s.calibration, p);
    std::uint64_t key = functional_key(s.raw, s.calibration, p);
    std::filesystem::path dir;
    explicit CachedSmallScene(const std::string& tag)
        : dir(std::filesystem::temp_directory_path() / ("plensim_fc_" + tag + "_" + std::to_string(::getpid()))) {}
    ~CachedSmallScene() {
        std::error_code ec;
        std::filesystem::remove_all(dir, ec);
    }
    void store() const { store_functional_frame(dir.string(), key, {g.census, g.matches, g.depth}); }
    std::optional<FunctionalFrame> load() const { return load_functional_frame(dir.string(), key, s.raw.width, s.raw.height); }
};
}  // namespace

TEST_CASE("A stored functional frame reads back identically under its key", "[golden][cache]") {
    const CachedSmallScene c("back");
    c.store();
    const std::optional<FunctionalFrame> back = c.load();
    REQUIRE(back.has_value());
    CHECK(back->census == c.g.census);
    CHECK(back->depth == c.g.depth);
    CHECK(count_match_differences(back->matches.matches, c.g.matches.matches) == 0);
    CHECK(count_work_differences(back->matches.work, c.g.matches.work) == 0);
}

TEST_CASE("Storing a functional frame removes the staged files of ended runs, not those of running ones", "[golden][cache]") {
    const CachedSmallScene c("stale");
    std::filesystem::create_directories(c.dir);
    // A child that has exited and been reaped: its pid names no process (a run killed mid-write).
    const pid_t ended = ::fork();
    if (ended == 0) ::_exit(0);
    REQUIRE(ended > 0);
    REQUIRE(::waitpid(ended, nullptr, 0) == ended);
    const std::filesystem::path stale = c.dir / ("00000000000000aa.plf.partial." + std::to_string(ended));
    const std::filesystem::path live = c.dir / ("00000000000000bb.plf.partial." + std::to_string(::getpid()));
    const std::filesystem::path other = c.dir / "notes.partial.txt";
    for (const auto& f : {stale, live, other}) std::ofstream(f) << "half";
    c.store();
    CHECK_FALSE(std::filesystem::exists(stale));
    CHECK(std::filesystem::exists(live));
    CHECK(std::filesystem::exists(other));
}

TEST_CASE("A run that only reads the functional cache removes the staged files of ended runs too", "[golden][cache]") {
    // the frame is stored already, so no store clears what a run killed mid-write left beside it
    const CachedSmallScene c("stale_reader");
    c.store();
    const pid_t ended = ::fork();
    if (ended == 0) ::_exit(0);
    REQUIRE(ended > 0);
    REQUIRE(::waitpid(ended, nullptr, 0) == ended);
    const std::filesystem::path stale = functional_frame_path(c.dir.string(), c.key) + ".partial." + std::to_string(ended);
    std::ofstream(stale) << "half";
    prepare_functional_cache_dir(c.dir.string());   // what every run with the cache does first
    CHECK_FALSE(std::filesystem::exists(stale));
    CHECK(c.load().has_value());
}

TEST_CASE("A stored functional frame with one flipped bit is not read back", "[golden][cache]") {
    const CachedSmallScene c("flip");
    c.store();
    const std::filesystem::path file = *std::filesystem::directory_iterator(c.dir);
    {
        // One bit in the middle of the depth map, the last plane before the checksum.
        std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
        f.seekg(-1000, std::ios::end);
        char byte = 0;
        f.read(&byte, 1);
        byte = static_cast<char>(byte ^ 1);
        f.seekp(-1000, std::ios::end);
        f.write(&byte, 1);
    }
    CHECK_FALSE(c.load().has_value());
}

TEST_CASE("The functional key changes with the image, the calibration and the algorithm, not the thread count", "[golden][cache]") {
    const RenderedScene s = render_scene(builtin_scene("small"));
    AlgorithmParams p;
    const std::uint64_t k = functional_key(s.raw, s.calibration, p);
    GreyImage other = s.raw;
    other.data[100] ^= 1;
    CHECK(functional_key(other, s.calibration, p) != k);
    Calibration c = s.calibration;
    c.diameter_px += 0.01;
    CHECK(functional_key(s.raw, c, p) != k);
    AlgorithmParams q = p;
    q.census_window = 3;
    CHECK(functional_key(s.raw, s.calibration, q) != k);
    q = p;
    q.threads = 2;
    CHECK(functional_key(s.raw, s.calibration, q) == k);
}

TEST_CASE("The functional key tells apart calibrations that differ below the calibration file's 12 decimals", "[golden][cache]") {
    // A lens border of 2 and of 2.0000000000001 classify other pixels as valid (Eq. 12) and give
    // other depth maps; hashed as the file writes them (%.12f) they were one key, and a run of
    // the second read the first one's cached results.
    const RenderedScene s = render_scene(builtin_scene("small"));
    const AlgorithmParams p;
    Calibration a = s.calibration, b = s.calibration;
    a.lens_border_px = 2.0;
    b.lens_border_px = 2.0000000000001;
    REQUIRE(calibration_to_xml_text(a) == calibration_to_xml_text(b));
    CHECK(functional_key(s.raw, a, p) != functional_key(s.raw, b, p));
}

TEST_CASE("A damaged functional-cache file is ignored", "[golden][cache]") {
    const std::string dir = (std::filesystem::temp_directory_path() / ("plensim_fc_bad_" + std::to_string(::getpid()))).string();
    std::filesystem::create_directories(dir);
    write_text_file_atomic(dir + "/00000000000000ff.plf", "PLFCACH1 garbage");
    CHECK_FALSE(load_functional_frame(dir, 0xff, 160, 128).has_value());
    std::filesystem::remove_all(dir);
}

TEST_CASE("Processes that prepare one functional-cache directory at the same time all succeed", "[golden][cache]") {
    // Sweep points start together and share one cache (apps/sweep_command.cpp). Each round starts
    // eight threads on a fresh nested path at once; none may see another's new directory as an error.
    const std::filesystem::path root =
        std::filesystem::temp_directory_path() / ("plensim_fc_race_" + std::to_string(::getpid()));
    constexpr int kRounds = 200, kThreads = 8;
    int failures = 0;
    for (int round = 0; round < kRounds; ++round) {
        const std::string dir = (root / std::to_string(round) / "a" / "functional_cache").string();
        std::atomic<int> waiting{kThreads}, failed{0};
        std::vector<std::thread> threads;
        for (int t = 0; t < kThreads; ++t)
            threads.emplace_back([&] {
                waiting.fetch_sub(1);
                while (waiting.load() > 0) {}   // start together
                try {
                    prepare_functional_cache_dir(dir);
                } catch (const InputError&) {
                    failed.fetch_add(1);
                }
            });
        for (std::thread& t : threads) t.join();
        failures += failed.load();
        CHECK(std::filesystem::is_directory(dir));
    }
    std::filesystem::remove_all(root);
    CHECK(failures == 0);
}

TEST_CASE("The depth map equals depth_of_pixel on every pixel, float and fixed point, with and without lens-type ranges", "[golden][depth]") {
    // evaluate_depth uses a (target, candidate, lens type) table; depth_of_pixel is the per-pixel form.
    const RenderedScene& s = rendered("rotated_noninteger");
    for (const bool ranges : {false, true})
        for (const bool fixed : {false, true}) {
            AlgorithmParams params = fixed ? fixed_q8_8() : AlgorithmParams{};
            params.use_lens_type_depth_range = ranges;
            const GoldenResult r = run_golden_model(s.raw, s.calibration, params);
            std::size_t diff = 0, estimated = 0;
            for (std::size_t p = 0; p < r.depth.size(); ++p) {
                const float v = depth_of_pixel(r.matches.matches.data[p], p, r.plan, r.geometry, s.calibration, params);
                diff += std::memcmp(&v, &r.depth.data[p], sizeof v) != 0;
                estimated += v > 0.0f;
            }
            CHECK(estimated > 0);
            CHECK(diff == 0);
        }
}
