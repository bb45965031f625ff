#include "kernels/golden.h"

#include <chrono>
#include <string>

#include "kernels/census.h"
#include "kernels/errors.h"

namespace plensim {
namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

GoldenModel::GoldenModel(const Calibration& calibration, int width, int height, const AlgorithmParams& params)
    : calibration_(calibration), params_(params) {
    params_.validate();
    const auto t0 = std::chrono::steady_clock::now();
    const LensLattice lattice(calibration, width, height);
    geometry_ = compute_mla_geometry(lattice, calibration, width, height);
    plan_ = make_search_plan(lattice, geometry_, params_);
    census_ = std::make_unique<FrameCensus>(geometry_, CensusShape::of(params_));
    search_ = std::make_unique<SliceSearch>(geometry_, plan_, params_, SliceAxis::rows);
    if (!search_->usable()) search_.reset();
    setup_ms_ = ms_since(t0);
}

GoldenModel::~GoldenModel() = default;

void GoldenModel::run(const GreyImage& image, GoldenFrame& out) {
    if (image.width != geometry_.width || image.height != geometry_.height)
        throw InputError("frame of " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                         " px given to a golden model set up for " + std::to_string(geometry_.width) + "x" +
                         std::to_string(geometry_.height));
    out.times = StageTimes{};
    const auto t_start = std::chrono::steady_clock::now();
    auto t0 = t_start;
    census_->transform(image, out.census);
    out.times.census_ms = ms_since(t0);
    t0 = std::chrono::steady_clock::now();
    if (search_) {
        // Every pixel's results are written by the search, so the reused planes need no clearing.
        out.matches.matches.reshape(image.width, image.height);
        out.matches.work.reshape(image.width, image.height);
        for (int y = 0; y < image.height; ++y) search_->set_slice(y, &out.census.data[out.census.index(0, y)]);
        search_->search_slices(0, image.height, out.matches, params_.threads);
    } else {
        out.matches = best_match(out.census, geometry_, plan_, params_);
    }
    out.times.best_match_ms = ms_since(t0);
    t0 = std::chrono::steady_clock::now();
    evaluate_depth(out.matches, plan_, geometry_, calibration_, params_, out.depth);
    out.times.depth_ms = ms_since(t0);
    out.times.total_ms = ms_since(t_start);
}

GoldenFrame GoldenModel::run(const GreyImage& image) {
    GoldenFrame f;
    run(image, f);
    return f;
}

GoldenResult run_golden_model(const GreyImage& image, const Calibration& calibration, const AlgorithmParams& params) {
    GoldenModel model(calibration, image.width, image.height, params);
    GoldenFrame f = model.run(image);
    // The model is not used again: its geometry and plan move into the result.
    GoldenResult r{std::move(model.geometry_), std::move(model.plan_), std::move(f.census), std::move(f.matches), std::move(f.depth),
                   f.times};
    r.times.preprocessing_ms = model.setup_ms();
    r.times.total_ms = model.setup_ms() + f.times.total_ms;   // kernel time: the copies of the result are not counted
    return r;
}

}  // namespace plensim
