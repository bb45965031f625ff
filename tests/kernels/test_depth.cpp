// Depth evaluation (Eqs. 3-4, 9, 10), fixed point, and the metrics of Tables 2-3.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "kernels/depth.h"
#include "kernels/metrics.h"
#include "kernels/report_json.h"

using namespace plensim;

TEST_CASE("Virtual depth is baseline over disparity in float32 (Eq. 3)", "[depth]") {
    // b = 1 * 23, Delta d = 5.75 -> v = 4
    CHECK(virtual_depth(23.0, 5.75, DepthArithmetic::floating_point, {}) == 4.0f);
    CHECK(virtual_depth(23.2136, 7.0, DepthArithmetic::floating_point, {}) == Approx(3.31623).epsilon(1e-5));
}

TEST_CASE("Fixed-point Q8.8 virtual depth truncates the rounded quotient", "[depth]") {
    const FixedPointFormat q88{8, 8};
    // 23*256 = 5888, 5.75*256 = 1472, (5888 << 8) / 1472 = 1024 -> 4.0
    CHECK(virtual_depth(23.0, 5.75, DepthArithmetic::fixed_point, q88) == 4.0f);
    // round(23.2136*256) = 5943, 7*256 = 1792, 5943*256 / 1792 = 849 -> 3.31640625
    CHECK(virtual_depth(23.2136, 7.0, DepthArithmetic::fixed_point, q88) == 3.31640625f);
}

TEST_CASE("Fixed-point virtual depth saturates at 2^I - 2^-F", "[depth]") {
    // Q2.8: 92 / 1 = 92 does not fit, max = 1023 / 256 = 3.99609375
    CHECK(virtual_depth(92.0, 1.0, DepthArithmetic::fixed_point, {2, 8}) == 3.99609375f);
}

TEST_CASE("Fixed and floating point agree within the quantisation bound", "[depth]") {
    // Operands rounded to 2^-13 and the quotient truncated to 2^-12:
    // |v_fixed - v_float| <= v (2^-13/b + 2^-13/d) + 2^-12 (+ float32 rounding)
    const FixedPointFormat q612{6, 12};
    const double half_lsb = 1.0 / 8192.0;
    for (double b : {23.2136, 40.2071, 92.8545})
        for (double d = 1.0; d <= 22.0; d += 0.37) {
            const float f = virtual_depth(b, d, DepthArithmetic::floating_point, {});
            const float q = virtual_depth(b, d, DepthArithmetic::fixed_point, q612);
            const double bound = f * (half_lsb / b + half_lsb / d) + 2.0 * half_lsb + f * 1e-6;
            if (f < 63.0f) REQUIRE(std::abs(f - q) <= bound);
        }
}

TEST_CASE("Object distances leave out the estimates whose main-lens image lies within the focal length", "[depth]") {
    // f = 10, b_Lm = 5, b_Ls = 1: v = 2 gives b_m = 7 <= f (Eq. 9 would give a_m = -23.3 mm, no
    // real object); v = 10 gives b_m = 15, a_m = 10 * 15 / 5 = 30 mm; 0 is no estimate.
    const CameraConstants cam{10.0, 5.0, 1.0};
    DepthMap depth(3, 1);
    depth.data = {2.0f, 10.0f, 0.0f};
    const nlohmann::json j = object_distance_to_json(depth, cam);
    CHECK(j["estimates"] == 1);
    CHECK(j["image_within_focal_length"] == 1);
    CHECK(j["min_mm"].get<double>() == Approx(30.0));
    CHECK(j["max_mm"].get<double>() == Approx(30.0));
    CHECK(object_distance_warning(j, cam, "cam.yaml").rfind("cam.yaml: 1 depth estimates put the main lens's image within its focal length", 0) == 0);
    CHECK(object_distance_warning(object_distance_to_json(depth, CameraConstants{1.0, 5.0, 1.0}), cam, "cam.yaml").empty());
}

TEST_CASE("Fixed-point virtual depth with 29 fraction bits saturates a long baseline instead of overflowing", "[depth]") {
    // Q1.29: the dividend 40.2 * 2^29 * 2^29 is over 2^63 (it wrapped to a wrong quotient before
    // 2026-12-25); the true quotient 40.2 / 23.2 = 1.73 fits Q1.29 and is truncated to it
    const FixedPointFormat q129{1, 29};
    const double scale = std::ldexp(1.0, 29);
    const double b_q = std::round(40.2 * scale), d_q = std::round(23.2 * scale);
    const double expected = std::floor(b_q * scale / d_q) / scale;   // exact in double to 2^-29 here: < 2^53 significant
    CHECK(virtual_depth(40.2, 23.2, DepthArithmetic::fixed_point, q129) == static_cast<float>(expected));
    // 40.2 / 10 = 4.02 is past Q1.29's largest, 2 - 2^-29 (2.0 in float32)
    CHECK(virtual_depth(40.2, 10.0, DepthArithmetic::fixed_point, q129) == static_cast<float>(2.0 - std::ldexp(1.0, -29)));
}

TEST_CASE("Saturated estimates are those at the fixed point's largest value, none in float32", "[depth]") {
    AlgorithmParams p;
    p.arithmetic = DepthArithmetic::fixed_point;
    p.fixed_point = {2, 2};   // Q2.2 holds up to (2^4 - 1) / 4 = 3.75
    DepthMap depth(4, 1);
    depth.data = {3.75f, 1.5f, 0.0f, 3.75f};
    CHECK(saturated_estimates(depth, p) == 2);
    // A plan without candidates predicts no saturation (fixed_point_saturation), so these two are unpredicted.
    CHECK(unpredicted_saturation_warning(depth, SearchPlan{}, Calibration{}, p) ==
          "Q2.2: 2 of 3 depth estimates saturated at its largest virtual depth 3.75; more integer bits hold them");
    p.arithmetic = DepthArithmetic::floating_point;
    CHECK(saturated_estimates(depth, p) == 0);
}

TEST_CASE("Object distance follows the thin-lens relation of Eq. 9", "[depth]") {
    // f = 100, b_Lm = 100, b_Ls = 2.5, v = 4: b_m = 110 -> a_m = 100 * 110 / 10 = 1100 mm
    const CameraConstants cam{100.0, 100.0, 2.5};
    CHECK(object_distance_mm(4.0, cam) == Approx(1100.0));
}

TEST_CASE("Metrics of a four-pixel example", "[metrics]") {
    DepthMap est(4, 1), truth(4, 1);
    est.data = {2.0f, 3.0f, 0.0f, 5.0f};
    truth.data = {2.5f, 3.0f, 4.0f, 3.0f};
    const Plane<std::uint8_t> area(4, 1, 1);
    const DepthMetrics m = compute_metrics(est, area, &truth);
    // errors -0.5, 0, +2 on the three compared pixels
    CHECK(m.valid_pixels == 3);
    CHECK(m.compared_pixels == 3);
    CHECK(m.density == Approx(0.75));
    CHECK(m.bad_pixel_rate_percent == Approx(100.0 / 3.0));
    CHECK(m.abs_rel_error == Approx((0.5 / 2.5 + 2.0 / 3.0) / 3.0));
    CHECK(m.std_deviation == Approx(std::sqrt(4.25 / 3.0 - 0.25)));
    CHECK(m.rmse == Approx(std::sqrt(4.25 / 3.0)));
}

TEST_CASE("Truth of NaN, infinity, 0 or below marks no truth: those pixels are not compared", "[metrics]") {
    // The four-pixel example's compared pixels (errors -0.5, 0, +2), plus four estimates whose
    // truth is missing in the ways depth-map files mark it.
    DepthMap est(8, 1), truth(8, 1);
    est.data = {2.0f, 3.0f, 0.0f, 5.0f, 2.0f, 2.0f, 2.0f, 2.0f};
    truth.data = {2.5f, 3.0f, 4.0f, 3.0f, std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                  0.0f, -1.0f};
    const Plane<std::uint8_t> area(8, 1, 1);
    const DepthMetrics m = compute_metrics(est, area, &truth);
    CHECK(m.valid_pixels == 7);
    CHECK(m.compared_pixels == 3);
    CHECK(m.bad_pixel_rate_percent == Approx(100.0 / 3.0));
    CHECK(m.abs_rel_error == Approx((0.5 / 2.5 + 2.0 / 3.0) / 3.0));
    CHECK(m.rmse == Approx(std::sqrt(4.25 / 3.0)));
}

TEST_CASE("Metrics without ground truth report density only", "[metrics]") {
    DepthMap est(2, 1);
    est.data = {0.0f, 4.0f};
    const Plane<std::uint8_t> area(2, 1, 1);
    const DepthMetrics m = compute_metrics(est, area, nullptr);
    CHECK(m.valid_pixels == 1);
    CHECK(m.compared_pixels == 0);
    CHECK(m.density == Approx(0.5));
}

TEST_CASE("Metrics with a truth but no pixel to compare report the errors as null, not as a perfect 0", "[metrics]") {
    // One estimate; the truth is negative there (no truth value): nothing compared.
    DepthMap est(2, 1), truth(2, 1);
    est.data = {0.0f, 4.0f};
    truth.data = {-5.0f, -5.0f};
    const Plane<std::uint8_t> area(2, 1, 1);
    const nlohmann::json j = metrics_to_json(compute_metrics(est, area, &truth), true);
    CHECK(j["compared_pixels"] == 0);
    for (const char* key : {"bad_pixel_rate_percent", "abs_rel_error", "rmse", "std_deviation"}) CHECK(j[key].is_null());
    CHECK(j["density"].get<double>() == Approx(0.5));
}

TEST_CASE("Q(I.F) holds virtual depths up to (2^(I+F) - 1) / 2^F", "[depth]") {
    CHECK(fixed_point_largest({2, 2}) == 3.75);            // 15 / 4
    CHECK(fixed_point_largest({8, 8}) == 255.99609375);    // 65535 / 256
    CHECK(fixed_point_largest({1, 0}) == 1.0);
}

TEST_CASE("A fixed point too narrow for the plan's largest depth is named, one wide enough is not", "[depth]") {
    // One target of baseline 46.4 px with candidates of disparity 2 and 8 px: depths 23.2 and 5.8.
    SearchPlan plan;
    TargetPlan t;
    t.baseline_px = 46.4;
    t.candidates = {Candidate{0, 0, 2.0}, Candidate{0, 0, 8.0}, Candidate{0, 0, 0.0}};   // disparity 0 gives no depth
    plan.targets.push_back(t);
    CHECK(largest_plan_virtual_depth(plan) == Approx(23.2));
    AlgorithmParams p;
    p.arithmetic = DepthArithmetic::fixed_point;
    p.fixed_point = {4, 4};   // up to 15.9375
    const Calibration no_ranges;   // depth_max 0 for every lens type: the plan alone decides
    CHECK(fixed_point_saturation(plan, no_ranges, p) ==
          "Q4.4 holds virtual depths up to 15.9375, this camera's search and lens types reach 23.2; larger ones saturate");
    p.fixed_point = {5, 4};   // up to 31.9375
    CHECK(fixed_point_saturation(plan, no_ranges, p).empty());
    // Lens types in focus up to v = 12: the plan's 23.2 is beyond every range, Q4.4 holds what matters
    Calibration ranged;
    ranged.lens_types[0].depth_max = 3.2;
    ranged.lens_types[2].depth_max = 12.0;
    p.fixed_point = {4, 4};
    CHECK(fixed_point_saturation(plan, ranged, p).empty());
    p.fixed_point = {3, 4};   // up to 7.9375 < 12
    CHECK(fixed_point_saturation(plan, ranged, p) ==
          "Q3.4 holds virtual depths up to 7.9375, this camera's search and lens types reach 12; larger ones saturate");
    p.arithmetic = DepthArithmetic::floating_point;
    p.fixed_point = {1, 0};
    CHECK(fixed_point_saturation(plan, no_ranges, p).empty());
}
