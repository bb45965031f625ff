#pragma once
// The frame a command works on: a raw image with its calibration (and optional ground
// truth and camera constants), or the embedded default scene when no image is given.
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "kernels/calibration.h"
#include "kernels/plane.h"

namespace plensim::app {

struct FrameInputOptions {
    std::string image_path;
    std::string calibration_path;
    std::string truth_path;
    std::string camera_path;
    std::string bayer = "none";   // the colour filter array of a one-channel mosaic (kernels/image_io.h)
    int sample_bits = 0;          // significant bits of a 16-bit image's samples (0: all 16)
    // How the messages name the inputs: run's options, or a sweep's `input:` keys and its options.
    struct Names {
        std::string image = "--image", calib = "--calib", sample_bits = "--sample-bits";
    } names;
};

struct FrameInput {
    GreyImage image;
    Calibration calibration;
    std::optional<DepthMap> truth;
    CameraConstants camera;
    std::string camera_file;             // where `camera` came from ("" when not given)
    nlohmann::json description;
    std::vector<std::string> warnings;   // about the image (a flat frame, unused sample bits); see print_input_warnings
};

void add_frame_input_options(CLI::App& cmd, FrameInputOptions& options);
// Throws InputError naming the file and the problem.
FrameInput load_frame_input(const FrameInputOptions& options);
// The frame's warnings on stderr, one line each: called once the command is past every check
// that could refuse its input or its design, so a refusal stays one line.
void print_input_warnings(const FrameInput& frame);
// After the search, the warning of flat_window_warning (kernels/metrics.h) for `flat` of the
// `estimates`, unless the whole frame is one grey level, which print_input_warnings has said.
void print_flat_window_warning(const FrameInput& frame, std::size_t flat, std::size_t estimates, int census_window);
// InputError naming both when an output file (`outputs`: the option or file that names it, and its
// path) is one of the frame's input files, or one of `other_inputs` (what it is, e.g. "design
// file", and its path): writing it would destroy the input.
void check_outputs_spare_inputs(const FrameInputOptions& options,
                                const std::vector<std::pair<std::string, std::string>>& outputs,
                                const std::vector<std::pair<std::string, std::string>>& other_inputs = {});

}  // namespace plensim::app
