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

TEST_CASE("Golden model accuracy on r5_default: BPR <= 39 %, density >= 0.71", "[accuracy]") {
    // Measured 2026-12-12: BPR 36.79 %, density 0.737 (146622 of 198889 valid pixels).
    const DepthMetrics m = golden_metrics("r5_default");
    INFO("BPR " << m.bad_pixel_rate_percent << " %, density " << m.density);
    CHECK(m.bad_pixel_rate_percent <= 39.0);
    CHECK(m.density >= 0.71);
}

TEST_CASE("Golden model accuracy on r5_planes: BPR <= 39 %, density >= 0.72", "[accuracy]") {
    // Measured 2026-12-12: BPR 36.63 %, density 0.741 (147317 of 198889 valid pixels).
    const DepthMetrics m = golden_metrics("r5_planes");
    INFO("BPR " << m.bad_pixel_rate_percent << " %, density " << m.density);
    CHECK(m.bad_pixel_rate_percent <= 39.0);
    CHECK(m.density >= 0.72);
}

TEST_CASE("Golden model accuracy on rotated_noninteger: BPR <= 36 %, density >= 0.76", "[accuracy]") {
    // Measured 2026-12-12: BPR 33.75 %, density 0.782 (182008 of 232654 valid pixels).
    const DepthMetrics m = golden_metrics("rotated_noninteger");
    INFO("BPR " << m.bad_pixel_rate_percent << " %, density " << m.density);
    CHECK(m.bad_pixel_rate_percent <= 36.0);
    CHECK(m.density >= 0.76);
}

TEST_CASE("Golden model accuracy on small: BPR <= 48 %, density >= 0.56", "[accuracy]") {
    // Measured 2026-12-12: BPR 45.55 %, density 0.586 (8536 of 14566 valid pixels).
    const DepthMetrics m = golden_metrics("small");
    INFO("BPR " << m.bad_pixel_rate_percent << " %, density " << m.density);
    CHECK(m.bad_pixel_rate_percent <= 48.0);
    CHECK(m.density >= 0.56);
}

TEST_CASE("On r5_default the image census has a BPR at least 5 points below the micro_image census", "[accuracy]") {
    // Measured 2026-12-12: 36.79 % (image) against 44.46 % (micro_image). Masking the window to the
    // valid micro-image makes two windows near the rim alike wherever the rim lies at the same place
    // in both, which pulls matches towards zero disparity (docs/algorithm.md).
    const RenderedScene s = render_scene(builtin_scene("r5_default"));
    AlgorithmParams masked;
    masked.census_neighbourhood = CensusNeighbourhood::micro_image;
    const GoldenResult with_mask = run_golden_model(s.raw, s.calibration, masked);
    const GoldenResult without = run_golden_model(s.raw, s.calibration, AlgorithmParams{});
    const double bpr_mask = compute_metrics(with_mask.depth, with_mask.geometry.valid, &s.truth).bad_pixel_rate_percent;
    const double bpr_image = compute_metrics(without.depth, without.geometry.valid, &s.truth).bad_pixel_rate_percent;
    INFO("BPR image " << bpr_image << " %, micro_image " << bpr_mask << " %");
    CHECK(bpr_image <= bpr_mask - 5.0);
}

TEST_CASE("The accuracy line says whether there was no estimate or no truth value to compare", "[accuracy]") {
    DepthMetrics none;   // no pixel estimated
    none.area_pixels = 10;
    CHECK(accuracy_text(none) == "no pixel has an estimate, so none to compare with the truth");
    DepthMetrics untrue = none;   // estimates, but the truth is 0 or NaN under each of them
    untrue.valid_pixels = 4;
    CHECK(accuracy_text(untrue) == "no estimate has a truth value to compare with (truth 0, negative, NaN or infinite there)");
    DepthMetrics compared = untrue;
    compared.compared_pixels = 4;
    compared.bad_pixel_rate_percent = 25.0;
    compared.abs_rel_error = 0.125;
    CHECK(accuracy_text(compared) == "BPR 25.00 %, AbsRel 0.125");
}

TEST_CASE("An estimate counts as a flat-window estimate when its census window holds one grey level", "[accuracy]") {
    // 12 x 6: columns 0-5 all 50, columns 6-11 x * 10 + y (every window there sees several levels).
    // A 5 x 5 window (half 2) at column x is flat when x + 2 <= 5, columns 0-3, in every row (the
    // border cuts the window, adding no level): 4 x 6 = 24, less the pixel (0, 0) without an
    // estimate: 23. A 3 x 3 window: columns 0-4, 5 x 6 - 1 = 29.
    GreyImage image(12, 6);
    for (int y = 0; y < 6; ++y)
        for (int x = 0; x < 12; ++x) image.at(x, y) = static_cast<std::uint8_t>(x < 6 ? 50 : x * 10 + y);
    DepthMap depth(12, 6, 2.0f);
    depth.at(0, 0) = 0.0f;
    CHECK(flat_window_estimates(image, depth, 5) == 23);
    CHECK(flat_window_estimates(image, depth, 3) == 29);
}

TEST_CASE("The flat-window warning is given when more than 1 % of the estimates are flat-window estimates", "[accuracy]") {
    CHECK(flat_window_warning("f.png", 0, 100, 5).empty());
    CHECK(flat_window_warning("f.png", 1, 100, 5).empty());   // 1 %: not more
    CHECK(flat_window_warning("f.png", 2, 100, 5) ==
          "f.png: 2 of the 100 depth estimates (2.0 %) come from pixels whose 5x5 census window holds one grey level (a black "
          "border, an unlit area, a clipped highlight): their code matches any flat candidate, so these depths are chance");
}
