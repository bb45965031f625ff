#include "apps/frame_input.h"

#include <algorithm>
#include <bit>
#include <cstdio>
#include <filesystem>
#include <numbers>

#include "apps/cli_checks.h"
#include "kernels/errors.h"
#include "kernels/image_io.h"
#include "kernels/lattice.h"
#include "kernels/metrics.h"
#include "kernels/scenes.h"
#include "kernels/synth_camera.h"

namespace plensim::app {

void add_frame_input_options(CLI::App& cmd, FrameInputOptions& o) {
    // An empty path (an unset shell variable) would silently mean "no such input".
    const CLI::Validator a_path([](std::string& v) { return v.empty() ? std::string("an empty path names no file") : std::string(); },
                                "PATH");
    cmd.add_option("--image", o.image_path, "raw plenoptic image (PNG/TIFF, 8/16 bit, grey or colour)")->check(a_path);
    cmd.add_option("--calib", o.calibration_path, "Raytrix RayCalibData XML of the image")->check(a_path);
    cmd.add_option("--truth", o.truth_path, "ground-truth virtual depth (PFM; 0, NaN or infinity = no truth)")->check(a_path);
    cmd.add_option("--camera", o.camera_path, "main-lens constants for Eq. 9 (YAML)")->check(a_path);
    cmd.add_option("--bayer", o.bayer,
                   "the image is a colour sensor's one-channel Bayer mosaic with this pattern (top-left 2 x 2 block): "
                   "rggb, bggr, grbg or gbrg; demosaiced to grey before the census (default none)")
        ->check(CLI::IsMember({"none", "rggb", "bggr", "grbg", "gbrg"}, CLI::ignore_case));
    cmd.add_option("--sample-bits", o.sample_bits,
                   "significant bits of a 16-bit image's samples, 9 to 16 (e.g. 12 for a 12-bit sensor): scaled to 8 bits "
                   "by 255 / (2^N - 1) instead of 255 / 65535")
        ->check(integer_in(9, 16));
}

namespace {
// 16-bit samples that stay below 2^12 (a 12-bit sensor's, stored in the low bits) are scaled by
// 255 / 65535 to a sixteenth of the 8-bit range, which the census sees as a flat, noisy image:
// a warning, since a dark 16-bit frame is possible too.
std::string unused_sample_bits_warning(const std::string& path, const ImageSamples& samples, int sample_bits) {
    constexpr int kWarnBelowBits = 13;
    const int bits = static_cast<int>(std::bit_width(samples.largest_sample));
    if (samples.file_bits != 16 || sample_bits != 0 || bits >= kWarnBelowBits || samples.largest_sample == 0) return {};
    char text[512];
    std::snprintf(text, sizeof text,
                  "%s: its 16-bit samples reach only %u (%d bits) and fill %.1f %% of the 8-bit range as read; "
                  "if the sensor has fewer bits, give them with --sample-bits (at least %d)",
                  path.c_str(), samples.largest_sample, bits, 100.0 * samples.largest_sample / 65535.0, std::max(9, bits));
    return text;
}
// A frame of one grey level (a lens cap, a blank or saturated exposure) gives every pixel the
// same census code, so every candidate matches: a dense depth map that means nothing.
std::string flat_image_warning(const std::string& path, const GreyImage& image) {
    if (image.data.empty()) return {};
    const auto [lo, hi] = std::minmax_element(image.data.begin(), image.data.end());
    if (*lo != *hi) return {};
    return path + ": every pixel is " + std::to_string(static_cast<int>(*lo)) +
           " (a blank, covered or saturated frame): the census sees no texture, so every candidate matches and the depth map "
           "means nothing";
}
// A TIFF whose Orientation tag asks a viewer to turn or mirror it is read as stored: the
// calibration describes the sensor's grid, and the PNG and JPEG readers ignore EXIF orientation too.
std::string ignored_orientation_warning(const std::string& path, const ImageSamples& samples) {
    if (samples.ignored_orientation == 1) return {};
    return path + ": its TIFF Orientation tag (" + std::to_string(samples.ignored_orientation) +
           ") asks a viewer to turn or mirror it; the sensor grid is read as stored, which the calibration must describe";
}
}  // namespace

FrameInput load_frame_input(const FrameInputOptions& o) {
    FrameInput f;
    if (!o.image_path.empty() && o.calibration_path.empty())
        throw InputError(located(o.image_path, 0, o.names.image + " needs " + o.names.calib + " (the RayCalibData XML of this image)"));
    if (o.image_path.empty() && !o.calibration_path.empty())
        throw InputError(located(o.calibration_path, 0, o.names.calib + " needs " + o.names.image + " (the raw image it calibrates)"));
    const BayerPattern bayer = bayer_pattern_from(o.bayer);
    if (bayer != BayerPattern::none && o.image_path.empty())
        throw InputError("--bayer " + o.bayer + " needs " + o.names.image + " (the embedded scene is grey)");
    if (o.sample_bits != 0 && o.image_path.empty())
        throw InputError(o.names.sample_bits + " needs " + o.names.image + " (the embedded scene is 8-bit)");
    if (o.image_path.empty()) {
        const SceneDescription scene = builtin_scene(kDefaultSceneName);
        RenderedScene rendered = render_scene(scene);
        f.image = std::move(rendered.raw);
        f.calibration = rendered.calibration;
        if (o.truth_path.empty()) f.truth = std::move(rendered.truth);
        f.description = {{"scene", scene.name}, {"embedded", true}};
    } else {
        ImageSamples samples;
        f.image = read_grey_image(o.image_path, bayer, o.sample_bits, &samples);
        // Said once the whole input is known to be good (print_input_warnings): a bad
        // calibration after them would make two lines of one refusal.
        for (std::string w : {ignored_orientation_warning(o.image_path, samples), unused_sample_bits_warning(o.image_path, samples, o.sample_bits),
                              flat_image_warning(o.image_path, f.image)})
            if (!w.empty()) f.warnings.push_back(std::move(w));
        f.calibration = read_calibration_xml(o.calibration_path);
        f.description = {{"image", o.image_path}, {"calibration", o.calibration_path}};
        if (bayer != BayerPattern::none) f.description["bayer"] = to_string(bayer);
        if (o.sample_bits != 0) f.description["sample_bits"] = o.sample_bits;
    }
    if (const CalibrationMisfit misfit = calibration_misfit(f.calibration, f.image.width, f.image.height); !misfit.what.empty())
        throw InputError(located(o.calibration_path.empty() ? "embedded scene" : o.calibration_path, misfit.line, misfit.what));
    // bases and lens types (file:line errors)
    if (const LensLattice lattice(f.calibration, f.image.width, f.image.height); lattice.bases_unturned()) {
        // A legitimate way to write a file, but also what a rotation mistyped in a turned file looks like.
        char text[512];
        std::snprintf(text, sizeof text,
                      "%s:%d: lens_base_x and lens_base_y fit the lattice only unturned by its rotation (%.4g deg), so they are "
                      "read in the lattice's own frame; if the file gives them turned, its rotation is wrong",
                      o.calibration_path.empty() ? "embedded scene" : o.calibration_path.c_str(), f.calibration.source.lens_base_x_line,
                      f.calibration.rotation_rad * 180.0 / std::numbers::pi);
        f.warnings.push_back(text);
    }
    if (std::string w = calibration_warning(f.calibration, o.calibration_path.empty() ? "embedded scene" : o.calibration_path); !w.empty())
        f.warnings.push_back(std::move(w));
    if (!o.truth_path.empty()) {
        DepthMap truth = read_pfm(o.truth_path);
        if (truth.width != f.image.width || truth.height != f.image.height)
            throw InputError(located(o.truth_path, 0, "ground truth is " + std::to_string(truth.width) + "x" +
                                                         std::to_string(truth.height) + ", image is " +
                                                         std::to_string(f.image.width) + "x" +
                                                         std::to_string(f.image.height) +
                                                         (o.image_path.empty() ? " (the embedded scene: no " + o.names.image + " was given)" : std::string())));
        f.truth = std::move(truth);
        f.description["truth"] = o.truth_path;
    }
    if (!o.camera_path.empty()) {
        f.camera = read_camera_constants_yaml(o.camera_path);
        f.camera_file = o.camera_path;
        f.description["camera"] = o.camera_path;
    }
    f.description["width"] = f.image.width;
    f.description["height"] = f.image.height;
    return f;
}

void print_input_warnings(const FrameInput& frame) {
    for (const std::string& w : frame.warnings) std::fprintf(stderr, "plensim: warning: %s\n", w.c_str());
}

void print_flat_window_warning(const FrameInput& frame, std::size_t flat, std::size_t estimates, int census_window) {
    if (!flat_image_warning("", frame.image).empty()) return;
    const std::string name = frame.description.contains("image") ? frame.description["image"].get<std::string>() : "the embedded scene";
    if (const std::string w = flat_window_warning(name, flat, estimates, census_window); !w.empty())
        std::fprintf(stderr, "plensim: warning: %s\n", w.c_str());
}

void check_outputs_spare_inputs(const FrameInputOptions& o, const std::vector<std::pair<std::string, std::string>>& outputs,
                                const std::vector<std::pair<std::string, std::string>>& other_inputs) {
    std::vector<std::pair<std::string, std::string>> inputs = {{"--image input", o.image_path},
                                                               {"--calib input", o.calibration_path},
                                                               {"--truth input", o.truth_path},
                                                               {"--camera input", o.camera_path}};
    inputs.insert(inputs.end(), other_inputs.begin(), other_inputs.end());
    for (const auto& [output, out_path] : outputs)
        for (const auto& [what, in_path] : inputs) {
            std::error_code ec;
            if (out_path.empty() || in_path.empty() || !std::filesystem::equivalent(out_path, in_path, ec)) continue;
            throw InputError(out_path + ": " + output + " would overwrite the " + what + "; write it elsewhere");
        }
}

}  // namespace plensim::app
