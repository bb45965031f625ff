#pragma once
// The whole golden model: pre-processing, census, best match, depth evaluation.
#include <optional>

#include "kernels/best_match.h"
#include "kernels/calibration.h"
#include "kernels/depth.h"
#include "kernels/lattice.h"
#include "kernels/metrics.h"
#include "kernels/params.h"

namespace plensim {

struct StageTimes {
    double preprocessing_ms = 0.0;
    double census_ms = 0.0;
    double best_match_ms = 0.0;
    double depth_ms = 0.0;
    double total_ms = 0.0;
};

struct GoldenResult {
    MlaGeometry geometry;
    SearchPlan plan;
    Plane<CensusCode> census;
    BestMatchResult matches;
    DepthMap depth;
    StageTimes times;
};

GoldenResult run_golden_model(const GreyImage& image, const Calibration& calibration, const AlgorithmParams& params);

}  // namespace plensim
