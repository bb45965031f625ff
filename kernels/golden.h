#pragma once
// The whole golden model: pre-processing, census, best match, depth evaluation.
#include <memory>
#include <optional>

#include "kernels/best_match.h"
#include "kernels/calibration.h"
#include "kernels/depth.h"
#include "kernels/lattice.h"
#include "kernels/metrics.h"
#include "kernels/params.h"

namespace plensim {

struct StageTimes {
    double preprocessing_ms = 0.0;   // the camera's set-up (GoldenModel's constructor); 0 for later frames
    double census_ms = 0.0;
    double best_match_ms = 0.0;
    double depth_ms = 0.0;
    double total_ms = 0.0;
};

// The per-frame outputs of the golden model.
struct GoldenFrame {
    Plane<CensusCode> census;
    BestMatchResult matches;
    DepthMap depth;
    StageTimes times;
};

struct GoldenResult {
    MlaGeometry geometry;
    SearchPlan plan;
    Plane<CensusCode> census;
    BestMatchResult matches;
    DepthMap depth;
    StageTimes times;
};

// The golden model of one camera: what depends only on the calibration, the frame size and the
// parameters (the MLA geometry of the pre-processing, Table 1 BS1pp/BS2pp; the search plan; the
// search's per-frame-invariant set-up) is built once, and every frame of that camera reuses it, as
// a camera's video stream would. Results are the same as run_golden_model's, frame by frame.
class GoldenModel {
public:
    GoldenModel(const Calibration& calibration, int width, int height, const AlgorithmParams& params);
    ~GoldenModel();
    GoldenModel(const GoldenModel&) = delete;
    GoldenModel& operator=(const GoldenModel&) = delete;

    // One frame of this camera (width x height); throws InputError for another size. `out` may hold
    // the previous frame's planes: they are reused (no fresh allocation per frame) and overwritten.
    void run(const GreyImage& image, GoldenFrame& out);
    [[nodiscard]] GoldenFrame run(const GreyImage& image);

    [[nodiscard]] const MlaGeometry& geometry() const { return geometry_; }
    [[nodiscard]] const SearchPlan& plan() const { return plan_; }
    [[nodiscard]] double setup_ms() const { return setup_ms_; }

private:
    friend GoldenResult run_golden_model(const GreyImage&, const Calibration&, const AlgorithmParams&);
    Calibration calibration_;
    AlgorithmParams params_;
    MlaGeometry geometry_;
    SearchPlan plan_;
    std::unique_ptr<FrameCensus> census_;
    std::unique_ptr<SliceSearch> search_;   // null when the frame is outside the fast search's limits
    double setup_ms_ = 0.0;
};

// One frame with its own set-up (GoldenModel built for it); times.preprocessing_ms is the set-up.
GoldenResult run_golden_model(const GreyImage& image, const Calibration& calibration, const AlgorithmParams& params);

}  // namespace plensim
