#include "kernels/depth.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

namespace plensim {

float virtual_depth(double baseline_px, double disparity_px, DepthArithmetic arithmetic, FixedPointFormat format) {
    if (!(disparity_px > 0.0)) return 0.0f;
    if (arithmetic == DepthArithmetic::floating_point)
        return static_cast<float>(baseline_px) / static_cast<float>(disparity_px);   // Eq. 3 in float32
    // Unsigned Q(I.F): operands rounded to nearest, quotient truncated, result saturated.
    const int f = format.fraction_bits;
    const std::int64_t scale = std::int64_t{1} << f;
    const std::int64_t b_q = std::llround(baseline_px * static_cast<double>(scale));
    const std::int64_t d_q = std::llround(disparity_px * static_cast<double>(scale));
    if (d_q <= 0 || b_q <= 0) return 0.0f;   // no depth without a disparity or a baseline
    const std::int64_t max_q = (std::int64_t{1} << (format.integer_bits + f)) - 1;
    // The dividend b_q * 2^F needs up to 2F + log2(baseline) + 1 bits: 128 hold any format of
    // kMaxBits (64 overflowed from Q1.29 at a 40-pixel baseline), as an HLS ap_ufixed widens it.
    __extension__ typedef unsigned __int128 wide;
    const wide quotient = (static_cast<wide>(b_q) << f) / static_cast<wide>(d_q);
    const std::int64_t v_q = quotient > static_cast<wide>(max_q) ? max_q : static_cast<std::int64_t>(quotient);
    return static_cast<float>(static_cast<double>(v_q) / static_cast<double>(scale));
}

double fixed_point_largest(FixedPointFormat format) {
    const double scale = std::ldexp(1.0, format.fraction_bits);
    return (std::ldexp(1.0, format.integer_bits + format.fraction_bits) - 1.0) / scale;
}

double largest_plan_virtual_depth(const SearchPlan& plan) {
    double largest = 0.0;
    for (const TargetPlan& tp : plan.targets)
        for (const Candidate& c : tp.candidates)
            if (c.disparity_px > 0.0)
                largest = std::max(largest, static_cast<double>(virtual_depth(tp.baseline_px, c.disparity_px, DepthArithmetic::floating_point, {})));
    return largest;
}

std::string fixed_point_saturation(const SearchPlan& plan, const Calibration& calibration, const AlgorithmParams& params) {
    if (params.arithmetic != DepthArithmetic::fixed_point) return "";
    double calibrated = 0.0;   // 0: the calibration gives no range
    for (const LensTypeCalibration& t : calibration.lens_types) calibrated = std::max(calibrated, t.depth_max);
    const double searched = largest_plan_virtual_depth(plan);
    const double reaches = calibrated > 0.0 ? std::min(searched, calibrated) : searched;
    const double holds = fixed_point_largest(params.fixed_point);
    if (reaches <= holds) return "";
    char text[220];
    std::snprintf(text, sizeof text, "Q%d.%d holds virtual depths up to %.6g, this camera's search and lens types reach %.6g; larger ones saturate",
                  params.fixed_point.integer_bits, params.fixed_point.fraction_bits, holds, reaches);
    return text;
}

std::size_t saturated_estimates(const DepthMap& depth, const AlgorithmParams& params) {
    if (params.arithmetic != DepthArithmetic::fixed_point) return 0;
    const auto largest = static_cast<float>(fixed_point_largest(params.fixed_point));
    return static_cast<std::size_t>(std::count(depth.data.begin(), depth.data.end(), largest));
}

std::string unpredicted_saturation_warning(const DepthMap& depth, const SearchPlan& plan, const Calibration& calibration,
                                           const AlgorithmParams& params) {
    const std::size_t count = saturated_estimates(depth, params);
    if (count == 0 || !fixed_point_saturation(plan, calibration, params).empty()) return "";
    const auto estimates = static_cast<std::size_t>(std::count_if(depth.data.begin(), depth.data.end(), [](float v) { return v > 0.0f; }));
    char text[240];
    std::snprintf(text, sizeof text, "Q%d.%d: %zu of %zu depth estimates saturated at its largest virtual depth %.6g; more integer bits hold them",
                  params.fixed_point.integer_bits, params.fixed_point.fraction_bits, count, estimates,
                  fixed_point_largest(params.fixed_point));
    return text;
}

double main_lens_image_distance_mm(double v, const CameraConstants& cam) {
    return cam.mla_to_main_lens_mm + v * cam.mla_to_sensor_mm;   // b_m = b_Lm + v b_Ls
}

double object_distance_mm(double v, const CameraConstants& cam) {
    const double b_m = main_lens_image_distance_mm(v, cam);
    return cam.focal_length_mm * b_m / (b_m - cam.focal_length_mm);   // Eq. 9
}

namespace {

// Depth of a match (target t, candidate k) for a reference lens of lens type `type`; 0 = rejected.
float depth_of_match(const TargetPlan& tp, std::size_t k, int type, const Calibration& calibration, const AlgorithmParams& params) {
    const Candidate& c = tp.candidates[k];
    const float v = virtual_depth(tp.baseline_px, c.disparity_px, params.arithmetic, params.fixed_point);
    if (v < params.min_virtual_depth) return 0.0f;
    if (params.use_lens_type_depth_range) {
        const LensTypeCalibration& range = calibration.lens_types[static_cast<std::size_t>(type)];
        if (v < range.depth_min || v > range.depth_max) return 0.0f;
    }
    return v;
}

// out[p] = lut[1 + t * stride + k] for a match (t, k), lut[0] (= 0) without one. No branch: matches
// and misses alternate along a row, so a branch per pixel would often be mispredicted.
void lookup_depths(const BestMatch* __restrict m, const float* __restrict lut, std::size_t stride, float* __restrict out,
                   std::size_t n) {
    for (std::size_t p = 0; p < n; ++p) {
        const std::int64_t t = m[p].target;
        const std::int64_t i = 1 + t * static_cast<std::int64_t>(stride) + m[p].candidate;
        out[p] = lut[t >= 0 ? i : 0];
    }
}

}  // namespace

float depth_of_pixel(const BestMatch& m, std::size_t p, const SearchPlan& plan, const MlaGeometry& geometry,
                     const Calibration& calibration, const AlgorithmParams& params) {
    if (m.target < 0) return 0.0f;
    const int type = params.use_lens_type_depth_range
                         ? geometry.lenses[static_cast<std::size_t>(geometry.lens_of_pixel.data[p])].type
                         : 0;
    return depth_of_match(plan.targets[static_cast<std::size_t>(m.target)], static_cast<std::size_t>(m.candidate), type,
                          calibration, params);
}

DepthMap evaluate_depth(const BestMatchResult& matches, const SearchPlan& plan, const MlaGeometry& geometry,
                        const Calibration& calibration, const AlgorithmParams& params) {
    DepthMap depth;
    evaluate_depth(matches, plan, geometry, calibration, params, depth);
    return depth;
}

void evaluate_depth(const BestMatchResult& matches, const SearchPlan& plan, const MlaGeometry& geometry,
                    const Calibration& calibration, const AlgorithmParams& params, DepthMap& depth) {
    // The depth depends only on (target, candidate) and, with the lens-type range, the lens type: one
    // table entry per (target, candidate, type) instead of a division per pixel.
    const std::size_t types = params.use_lens_type_depth_range ? calibration.lens_types.size() : 1;
    std::size_t stride = 0;   // entries per target
    for (const TargetPlan& tp : plan.targets) stride = std::max(stride, tp.candidates.size());
    // Entry 0 is "no match" (0); entry 1 + (t * stride + k) * types + type is the depth of (t, k, type).
    std::vector<float> table(1 + plan.targets.size() * stride * types, 0.0f);
    for (std::size_t t = 0; t < plan.targets.size(); ++t)
        for (std::size_t k = 0; k < plan.targets[t].candidates.size(); ++k)
            for (std::size_t type = 0; type < types; ++type)
                table[1 + (t * stride + k) * types + type] =
                    depth_of_match(plan.targets[t], k, static_cast<int>(type), calibration, params);
    depth.reshape(geometry.width, geometry.height);
    const BestMatch* m = matches.matches.data.data();
    float* out = depth.data.data();
    const std::size_t n = depth.size();
    if (types == 1) {
        lookup_depths(m, table.data(), stride, out, n);
        return;
    }
    for (std::size_t p = 0; p < n; ++p) {
        if (m[p].target < 0) {
            out[p] = 0.0f;
            continue;
        }
        const std::size_t type = static_cast<std::size_t>(geometry.lenses[static_cast<std::size_t>(geometry.lens_of_pixel.data[p])].type);
        out[p] = table[1 + (static_cast<std::size_t>(m[p].target) * stride + static_cast<std::size_t>(m[p].candidate)) * types + type];
    }
}

}  // namespace plensim
