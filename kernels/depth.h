#pragma once
// Depth evaluation: virtual depth v = b / Delta d (Eqs. 3-4, 10) and object distance (Eq. 9).
#include "kernels/best_match.h"
#include "kernels/calibration.h"
#include "kernels/params.h"

#include <string>

namespace plensim {

// Eq. 3 with b = l_n * d_L. Floating point in float32, or fixed point (unsigned, Q(I.F)):
// operands rounded to nearest, quotient truncated, saturated to 2^I - 2^-F.
float virtual_depth(double baseline_px, double disparity_px, DepthArithmetic arithmetic, FixedPointFormat format);

// The largest virtual depth Q(I.F) holds, (2^(I+F) - 1) / 2^F (larger quotients saturate to it).
double fixed_point_largest(FixedPointFormat format);
// The largest virtual depth the plan's candidates give (Eq. 3: baseline over disparity, in float),
// 0 for a plan without a candidate of positive disparity.
double largest_plan_virtual_depth(const SearchPlan& plan);
// With fixed-point arithmetic that cannot hold the depths this camera gives, why ("Q2.2 holds
// virtual depths up to 3.75, this camera's search and lens types reach 100; larger ones
// saturate"), else "". They reach the plan's largest depth, or the largest depth_max of the
// calibration's lens types where that is smaller (a search's smallest disparities give depths
// far beyond any lens type's range: chance matches, not depths a format must hold).
std::string fixed_point_saturation(const SearchPlan& plan, const Calibration& calibration, const AlgorithmParams& params);
// Measured rather than predicted: how many estimates of a fixed-point depth map sit at the
// format's largest value, i.e. saturated (0 in float32). The prediction above lets a lens type's
// depth_max bound the reach; a camera whose estimates pass it anyway still shows here.
std::size_t saturated_estimates(const DepthMap& depth, const AlgorithmParams& params);
// The one-line warning (without "plensim: warning: ") for the estimates of `depth` that saturated
// although fixed_point_saturation predicted none, else "" (none saturated, or it was predicted).
std::string unpredicted_saturation_warning(const DepthMap& depth, const SearchPlan& plan, const Calibration& calibration,
                                           const AlgorithmParams& params);

// b_m = b_Lm + v b_Ls: where the main lens images the point of virtual depth v (Eq. 9's input).
double main_lens_image_distance_mm(double virtual_depth, const CameraConstants& camera);
// Eq. 9: a_m = f_m (b_Lm + v b_Ls) / (b_Lm + v b_Ls - f_m).
double object_distance_mm(double virtual_depth, const CameraConstants& camera);

// Depth of one reference pixel (index into the image) from its best match; 0 = no estimate.
float depth_of_pixel(const BestMatch& match, std::size_t pixel, const SearchPlan& plan, const MlaGeometry& geometry,
                     const Calibration& calibration, const AlgorithmParams& params);

// Depth map from the best matches; 0 where no estimate or the estimate is rejected.
DepthMap evaluate_depth(const BestMatchResult& matches, const SearchPlan& plan, const MlaGeometry& geometry,
                        const Calibration& calibration, const AlgorithmParams& params);
// The same into `out`, whose storage is reused (every pixel is written).
void evaluate_depth(const BestMatchResult& matches, const SearchPlan& plan, const MlaGeometry& geometry,
                    const Calibration& calibration, const AlgorithmParams& params, DepthMap& out);

}  // namespace plensim
