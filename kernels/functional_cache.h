#pragma once
// The functional results of one frame (census codes, best matches, work counters, depth map), as
// a file keyed by what determines them: the image, the calibration, the algorithm parameters and
// the kernels' source code.
// Timing-only sweeps re-simulate a frame many times with different hardware parameters; the
// data and the trip counts are the same every time, so they are computed once.
#include <cstdint>
#include <optional>
#include <string>

#include "kernels/best_match.h"
#include "kernels/calibration.h"
#include "kernels/params.h"
#include "kernels/plane.h"

namespace plensim {

struct FunctionalFrame {
    Plane<CensusCode> census;
    BestMatchResult matches;
    DepthMap depth;
};

// FNV-1a 64 over the image samples, the calibration as XML text, the algorithm parameters and the
// fingerprint of kernels/ (build::kKernelSources).
std::uint64_t functional_key(const GreyImage& image, const Calibration& calibration, const AlgorithmParams& params);

// `dir/<key>.plf`; nullopt when absent, unreadable, of another size or failing its checksum (a
// damaged file is ignored, not trusted: the caller computes the frame and stores it again).
std::optional<FunctionalFrame> load_functional_frame(const std::string& dir, std::uint64_t key, int width, int height);
// Creates `dir` if needed; InputError when it is not a directory or cannot be created. Removes the
// staged files of processes no longer running (below), so a run that only reads the cache clears
// what an interrupted or killed writer left.
void prepare_functional_cache_dir(const std::string& dir);
// `dir/<key>.plf`, the file load_functional_frame reads and store_functional_frame writes.
std::string functional_frame_path(const std::string& dir, std::uint64_t key);
// Written atomically (temp file + rename), so a concurrent reader never sees half a file. The
// staged files `<key>.plf.partial.<pid>` of processes no longer running (a run ended by a signal or
// killed while it wrote) are removed first, so the cache does not keep what no run will finish.
void store_functional_frame(const std::string& dir, std::uint64_t key, const FunctionalFrame& frame);

}  // namespace plensim
