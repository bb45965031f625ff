// Accuracy of the golden model with default parameters against the synthetic ground truth.
// The issue asks for "BPR and density thresholds that the golden model meets on at least three
// scenes (the paper reports BPR ~ 18.4 % and density 0.50-0.84 on real data), written into the
// tests, tightened as the model improves". The current model is far from the paper's BPR; the
// thresholds pin the measured figures (BPR rounded up by about 2 points, density rounded down by
// about 0.03) so that a regression fails. When the model improves, lower them to the new figures.
#include <catch2/catch.hpp>

#include <string>

#include "kernels/golden.h"
#include "kernels/metrics.h"
#include "kernels/scenes.h"
#include "kernels/synth_camera.h"

using namespace plensim;

namespace {

DepthMetrics golden_metrics(const std::string& scene_name) {
    const RenderedScene s = render_scene(builtin_scene(scene_name));
    const GoldenResult r = run_golden_model(s.raw, s.calibration, AlgorithmParams{});
    const DepthMetrics m = compute_metrics(r.depth, r.geometry.valid, &s.truth);
    // Every estimate lies on the valid area, where the synthetic truth is defined (docs/synthetic-camera.md).
    CHECK(m.compared_pixels == m.valid_pixels);
    return m;
}

}  // namespace

TEST_CASE("Golden model accuracy on r5_default: BPR <= 47 %, density >= 0.71", "[accuracy]") {
    // Measured 2026-12-12: BPR 44.46 %, density 0.746 (148445 of 198889 valid pixels).
    const DepthMetrics m = golden_metrics("r5_default");
    INFO("BPR " << m.bad_pixel_rate_percent << " %, density " << m.density);
    CHECK(m.bad_pixel_rate_percent <= 47.0);
    CHECK(m.density >= 0.71);
}

TEST_CASE("Golden model accuracy on r5_planes: BPR <= 46 %, density >= 0.72", "[accuracy]") {
    // Measured 2026-12-12: BPR 43.62 %, density 0.750 (149111 of 198889 valid pixels).
    const DepthMetrics m = golden_metrics("r5_planes");
    INFO("BPR " << m.bad_pixel_rate_percent << " %, density " << m.density);
    CHECK(m.bad_pixel_rate_percent <= 46.0);
    CHECK(m.density >= 0.72);
}

TEST_CASE("Golden model accuracy on rotated_noninteger: BPR <= 43 %, density >= 0.75", "[accuracy]") {
    // Measured 2026-12-12: BPR 41.03 %, density 0.787 (183054 of 232654 valid pixels).
    const DepthMetrics m = golden_metrics("rotated_noninteger");
    INFO("BPR " << m.bad_pixel_rate_percent << " %, density " << m.density);
    CHECK(m.bad_pixel_rate_percent <= 43.0);
    CHECK(m.density >= 0.75);
}

TEST_CASE("Golden model accuracy on small: BPR <= 58 %, density >= 0.58", "[accuracy]") {
    // Measured 2026-12-12: BPR 55.57 %, density 0.613 (8927 of 14566 valid pixels).
    const DepthMetrics m = golden_metrics("small");
    INFO("BPR " << m.bad_pixel_rate_percent << " %, density " << m.density);
    CHECK(m.bad_pixel_rate_percent <= 58.0);
    CHECK(m.density >= 0.58);
}
