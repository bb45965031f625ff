#include "kernels/golden.h"

#include <chrono>

#include "kernels/census.h"

namespace plensim {
namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

GoldenResult run_golden_model(const GreyImage& image, const Calibration& calibration, const AlgorithmParams& params) {
    params.validate();
    GoldenResult r;
    const auto t_start = std::chrono::steady_clock::now();
    auto t0 = t_start;
    const LensLattice lattice(calibration, image.width, image.height);
    r.geometry = compute_mla_geometry(lattice, calibration, image.width, image.height);
    r.plan = make_search_plan(lattice, r.geometry, params);
    r.times.preprocessing_ms = ms_since(t0);
    t0 = std::chrono::steady_clock::now();
    r.census = census_transform(image, r.geometry, params.census_window);
    r.times.census_ms = ms_since(t0);
    t0 = std::chrono::steady_clock::now();
    r.matches = best_match(r.census, r.geometry, r.plan, params);
    r.times.best_match_ms = ms_since(t0);
    t0 = std::chrono::steady_clock::now();
    r.depth = evaluate_depth(r.matches, r.plan, r.geometry, calibration, params);
    r.times.depth_ms = ms_since(t0);
    r.times.total_ms = ms_since(t_start);
    return r;
}

}  // namespace plensim
