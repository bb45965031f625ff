#include "kernels/depth.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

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
    if (d_q <= 0) return 0.0f;
    const std::int64_t max_q = (std::int64_t{1} << (format.integer_bits + f)) - 1;
    const std::int64_t v_q = std::min((b_q << f) / d_q, max_q);
    return static_cast<float>(static_cast<double>(v_q) / static_cast<double>(scale));
}

double object_distance_mm(double v, const CameraConstants& cam) {
    const double b_m = cam.mla_to_main_lens_mm + v * cam.mla_to_sensor_mm;   // b_m = b_Lm + v b_Ls
    return cam.focal_length_mm * b_m / (b_m - cam.focal_length_mm);           // Eq. 9
}

float depth_of_pixel(const BestMatch& m, std::size_t p, const SearchPlan& plan, const MlaGeometry& geometry,
                     const Calibration& calibration, const AlgorithmParams& params) {
    if (m.target < 0) return 0.0f;
    const TargetPlan& tp = plan.targets[static_cast<std::size_t>(m.target)];
    const Candidate& c = tp.candidates[static_cast<std::size_t>(m.candidate)];
    const float v = virtual_depth(tp.baseline_px, c.disparity_px, params.arithmetic, params.fixed_point);
    if (v < params.min_virtual_depth) return 0.0f;
    if (params.use_lens_type_depth_range) {
        const int type = geometry.lenses[static_cast<std::size_t>(geometry.lens_of_pixel.data[p])].type;
        const LensTypeCalibration& range = calibration.lens_types[static_cast<std::size_t>(type)];
        if (v < range.depth_min || v > range.depth_max) return 0.0f;
    }
    return v;
}

DepthMap evaluate_depth(const BestMatchResult& matches, const SearchPlan& plan, const MlaGeometry& geometry,
                        const Calibration& calibration, const AlgorithmParams& params) {
    DepthMap depth(geometry.width, geometry.height, 0.0f);
    for (std::size_t p = 0; p < depth.size(); ++p)
        depth.data[p] = depth_of_pixel(matches.matches.data[p], p, plan, geometry, calibration, params);
    return depth;
}

}  // namespace plensim
