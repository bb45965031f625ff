#pragma once
// Raytrix RayCalibData calibration (see docs/calibration.md for the frame convention).
#include <array>
#include <string>

#include "kernels/vec2.h"

namespace plensim {

struct LensTypeCalibration {
    Vec2 offset;              // lens units, XML frame (y up), relative to lens (0,0)
    double depth_min = 0.0;   // virtual depth
    double depth_max = 0.0;   // virtual depth
};

// Where the fields came from, so that later checks (LensLattice) can name file and line.
struct CalibrationSource {
    std::string file = "calibration";
    int lens_base_x_line = 0;
    int lens_base_y_line = 0;
    int diameter_line = 0;
    int offset_line = 0;
    int lens_border_line = 0;
    std::array<int, 3> lens_type_line{};
};

struct Calibration {
    Vec2 offset_px;              // lens (0,0) relative to the image centre, XML frame (y up)
    double diameter_px = 0.0;    // lens pitch d_L
    double rotation_rad = 0.0;   // angle of the lattice's first axis, counter-clockwise, y up
    double lens_border_px = 0.0; // b_mu
    double tcp_virtual_depth = 0.0;
    Vec2 lens_base_x{1.0, 0.0};  // lens units; used only to choose the index axes i, j
    Vec2 lens_base_y{0.5, 0.8660254037844386};
    Vec2 sub_grid_base{1.7320508075688772, 3.0};
    std::array<LensTypeCalibration, 3> lens_types{};
    CalibrationSource source{};
};

// Main-lens constants for Eq. 9, all in millimetres.
struct CameraConstants {
    double focal_length_mm = 0.0;     // f_m
    double mla_to_main_lens_mm = 0.0; // b_Lm
    double mla_to_sensor_mm = 0.0;    // b_Ls
    [[nodiscard]] bool present() const { return focal_length_mm > 0.0; }
};

// Throws InputError("file:line: what") on missing, malformed or nonsensical fields.
Calibration read_calibration_xml(const std::string& path);
Calibration parse_calibration_xml_text(const std::string& text, const std::string& name_for_errors);
// Writes the same format (used by the synthetic camera). Atomic: temp file + rename.
void write_calibration_xml(const std::string& path, const Calibration& calibration);
// `digits`: the file's 12 decimals, or every value exactly (the shortest text that reads back as
// the same double), which tells apart calibrations the file's text would make one.
enum class CalibrationDigits { twelve_decimals, exact };
std::string calibration_to_xml_text(const Calibration& calibration, CalibrationDigits digits = CalibrationDigits::twelve_decimals);

// Why a calibration does not fit a width x height image (`what` empty when it does), and the line of
// its file that gives the value (0 for a calibration not read from a file): a micro-image must fit
// across the image's shorter side, at least two micro-images must keep valid pixels (Eq. 12) in it,
// and the offset must be a pixel offset (lens (0,0) may lie off the image, as in a cropped frame).
struct CalibrationMisfit {
    std::string what;
    int line = 0;
};
CalibrationMisfit calibration_misfit(const Calibration& calibration, int width, int height);
// "" or a warning for a calibration that fits but cannot give a depth: micro-images whose usable
// radius r_L - b_mu is under half a pixel hold at most their centre pixel, and a candidate of
// Eq. 15 (k >= 1 pixel from the target's centre) never lies in one, so no pixel is matched.
std::string calibration_warning(const Calibration& calibration, const std::string& file);

// YAML with keys focal_length_mm, mla_to_main_lens_mm, mla_to_sensor_mm.
CameraConstants read_camera_constants_yaml(const std::string& path);

}  // namespace plensim
