// The real `plensim` executable: `render` and `depth` outputs, and the bad-input contract of the
// issue: "Bad input — missing or corrupt image, unsupported bit depth, XML with missing or nonsense
// fields, a calibration that does not fit the image — gets a one-line error naming the file and the
// problem and a non-zero exit: no crash, no half-written output."
// main.cpp maps InputError to "plensim: error: <message>" and exit status 2.
#include <catch2/catch.hpp>

#include <csignal>

#include "tests/support/cli_process.h"
#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <sstream>
#include <string>

#include "kernels/golden.h"
#include "kernels/image_io.h"
#include "kernels/scenes.h"
#include "kernels/synth_camera.h"
#include "plensim_source_fingerprint.h"   // generated: the fingerprints the binary was built with

using namespace plensim;
namespace fs = std::filesystem;


namespace {

using test::quoted;
using test::read_file;
using test::RunResult;
using test::run_plensim;
using test::write_file;

struct TempDir : test::TempDir {
    explicit TempDir(const std::string& tag) : test::TempDir(tag, "plensim_cli_") {}
};

// `yaml` written as tmp/scene.yaml and rendered by plensim render into tmp/scene.
struct RenderedSceneFile {
    std::string scene, out;
    RunResult result;
};
RenderedSceneFile render_scene_file(const TempDir& tmp, const std::string& yaml) {
    const std::string scene = tmp / "scene.yaml", out = tmp / "scene";
    write_file(scene, yaml);
    return {scene, out, run_plensim(tmp, "render " + quoted(scene) + " --out " + quoted(out))};
}

// The `small` built-in scene (160x128) as plensim render writes it: raw.png, calibration.xml, truth.pfm.
struct SmallScene {
    std::string dir, raw, calib, truth;
    explicit SmallScene(const TempDir& tmp) : dir(tmp / "small") {
        write_rendered_scene(render_scene(builtin_scene("small")), dir);
        raw = dir + "/raw.png";
        calib = dir + "/calibration.xml";
        truth = dir + "/truth.pfm";
    }
};

std::string depth_args(const std::string& image, const std::string& calib, const std::string& out) {
    return "depth --image " + quoted(image) + " --calib " + quoted(calib) + " --out " + quoted(out);
}

// `plensim ARGS --out DIR/out` refused: exit status 2 and nothing written; returns its stderr.
std::string refused_command_line(const TempDir& tmp, const std::string& args) {
    const RunResult r = run_plensim(tmp, args + " --out " + quoted(tmp / "out"));
    CHECK(r.status == 2);
    CHECK_FALSE(fs::exists(tmp / "out"));
    return r.err;
}

// `plensim depth` on the small scene with `extra` options that it must refuse: a bad command line
// is bad input like a bad file, so exit status 2, one line, no depth map. The caller checks the line.
RunResult refused_depth_options(const TempDir& tmp, const std::string& extra) {
    const SmallScene s(tmp);
    const RunResult r = run_plensim(tmp, depth_args(s.raw, s.calib, tmp / "out") + " " + extra);
    CHECK(r.status == 2);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK_FALSE(fs::exists(tmp / "out/depth.pfm"));
    return r;
}

// 1-based line of the first occurrence of `needle` at or after `from` in `text`.
int line_of(const std::string& text, const std::string& needle, std::size_t from = 0) {
    const std::size_t pos = text.find(needle, from);
    REQUIRE(pos != std::string::npos);
    return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(pos), '\n'));
}

// Replaces the text between `open` (searched from `from`) and the next '<' with `value`.
std::string replace_element_text(std::string text, const std::string& open, const std::string& value,
                                 std::size_t from = 0) {
    const std::size_t pos = text.find(open, from);
    REQUIRE(pos != std::string::npos);
    const std::size_t begin = pos + open.size();
    const std::size_t end = text.find('<', begin);
    REQUIRE(end != std::string::npos);
    return text.replace(begin, end - begin, value);
}

// The error contract for bad input: status 2, exactly one line on stderr that starts with
// "plensim: error: " and names the offending file, and no output file in --out.
void check_input_error(const RunResult& r, const std::string& offending_file, const std::string& out_dir) {
    INFO("stderr: " << r.err);
    INFO("stdout: " << r.out);
    CHECK(r.status == 2);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK(r.err.ends_with("\n"));
    CHECK(r.err.starts_with("plensim: error: "));
    CHECK(r.err.find(offending_file) != std::string::npos);
    // Nothing half-written: no output file and no temporary file in the output directory.
    for (const char* name : {"depth.pfm", "depth.png", "summary.json"}) CHECK_FALSE(fs::exists(fs::path(out_dir) / name));
    if (fs::exists(out_dir)) CHECK(fs::is_empty(out_dir));
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Positive cases

TEST_CASE("plensim --version names the version and the build's source fingerprints, exit status 0", "[cli]") {
    // The fingerprints are what sweep resume and merge compare (docs/cluster.md): a user checks
    // that two nodes run the same build with this line.
    const TempDir tmp("version");
    const RunResult r = run_plensim(tmp, "--version");
    CHECK(r.status == 0);
    CHECK(r.out.rfind("plensim 0.", 0) == 0);
    CHECK(r.out.find("model sources " + std::string(build::kModelSources)) != std::string::npos);
    CHECK(r.out.find("kernels " + std::string(build::kKernelSources)) != std::string::npos);
    CHECK(std::count(r.out.begin(), r.out.end(), '\n') == 1);
}

TEST_CASE("plensim --version with anything after it is a one-line error, not a version line with exit 0", "[cli]") {
    const TempDir tmp("version_extra");
    CHECK(refused_command_line(tmp, "--version --foo") == "plensim: error: --version takes nothing after it, got '--foo'\n");
}

TEST_CASE("An unknown command is a one-line error naming it and the commands there are", "[cli]") {
    const TempDir tmp("unknown_command");
    CHECK(refused_command_line(tmp, "rn") ==
          "plensim: error: unknown command 'rn' (the commands: depth, render, run, sweep, merge, paper, check; see --help)\n");
}

// `plensim ARGS` refused with exit status 2; its stderr.
std::string refused_error(const TempDir& tmp, const std::string& args) {
    const RunResult r = run_plensim(tmp, args);
    CHECK(r.status == 2);
    return r.err;
}

TEST_CASE("A misspelt option is named, not the required option it left out", "[cli]") {
    const TempDir tmp("misspelt_option");
    // CLI11 checks required options first: it said only "--out is required".
    CHECK(refused_error(tmp, "depth --otu out") == "plensim: error: 'depth' does not take '--otu out' (see --help)\n");
    CHECK(refused_error(tmp, "render small --otu out") == "plensim: error: 'render' does not take '--otu out' (see --help)\n");
    CHECK_FALSE(fs::exists(tmp / "out"));
}

TEST_CASE("render without its scene or its --out names what is missing", "[cli]") {
    const TempDir tmp("render_missing");
    CHECK(refused_error(tmp, "render small") == "plensim: error: --out is required (see --help)\n");
    CHECK(refused_error(tmp, "render --out " + quoted(tmp / "x")) == "plensim: error: SCENE is required (see --help)\n");
    CHECK(refused_error(tmp, "render") == "plensim: error: SCENE and --out are required (see --help)\n");
    CHECK_FALSE(fs::exists(tmp / "x"));
}

TEST_CASE("An option before any command that is not plensim's own is a one-line error naming it", "[cli]") {
    const TempDir tmp("unknown_option");
    CHECK(refused_command_line(tmp, "--bogus run") ==
          "plensim: error: unknown option '--bogus' before a command (plensim COMMAND [OPTIONS]; the commands: depth, "
          "render, run, sweep, merge, paper, check; see --help)\n");
}

TEST_CASE("A 16-bit image whose samples use 12 bits or fewer gets a warning suggesting --sample-bits, and runs", "[cli]") {
    const TempDir tmp("twelve_bits");
    const SmallScene s(tmp);
    // The small scene's 8-bit samples times 16: a 12-bit sensor's 0..4080 in 16-bit samples.
    cv::Mat grey = cv::imread(s.raw, cv::IMREAD_UNCHANGED), wide;
    REQUIRE(grey.type() == CV_8UC1);
    grey.convertTo(wide, CV_16U, 16.0);
    double largest = 0;
    cv::minMaxLoc(wide, nullptr, &largest);
    REQUIRE(largest <= 4095);
    REQUIRE(largest >= 2048);   // 12 bits
    REQUIRE(cv::imwrite(tmp / "wide.png", wide));
    const RunResult r = run_plensim(tmp, depth_args(tmp / "wide.png", s.calib, tmp / "out"));
    CHECK(r.status == 0);
    char expected[320];
    std::snprintf(expected, sizeof expected,
                  "plensim: warning: %s: its 16-bit samples reach only %d (12 bits) and fill %.1f %% of the 8-bit range as read; "
                  "if the sensor has fewer bits, give them with --sample-bits (at least 12)\n",
                  (tmp / "wide.png").c_str(), static_cast<int>(largest), 100.0 * largest / 65535.0);
    CHECK(r.err == expected);
    // given its bits, the image is read as the sensor's and no warning is due
    const RunResult given = run_plensim(tmp, depth_args(tmp / "wide.png", s.calib, tmp / "out2") + " --sample-bits 12");
    CHECK(given.status == 0);
    CHECK(given.err.empty());
    // one sample of 4096 = 2^12 needs 13 bits: no longer a 12-bit sensor's, so no warning
    wide.at<std::uint16_t>(0, 0) = 4096;
    REQUIRE(cv::imwrite(tmp / "thirteen.png", wide));
    const RunResult thirteen = run_plensim(tmp, depth_args(tmp / "thirteen.png", s.calib, tmp / "out3"));
    CHECK(thirteen.status == 0);
    CHECK(thirteen.err.empty());
}

TEST_CASE("A frame of one grey level gets a warning that its depth map means nothing, and runs", "[cli]") {
    const TempDir tmp("flat_frame");
    const SmallScene s(tmp);
    const cv::Mat grey = cv::imread(s.raw, cv::IMREAD_UNCHANGED);
    REQUIRE(cv::imwrite(tmp / "black.png", cv::Mat(grey.rows, grey.cols, CV_8UC1, cv::Scalar(0))));
    const RunResult r = run_plensim(tmp, depth_args(tmp / "black.png", s.calib, tmp / "out"));
    CHECK(r.status == 0);
    CHECK(r.err == "plensim: warning: " + (tmp / "black.png") + ": every pixel is 0 (a blank, covered or saturated frame): the census "
                   "sees no texture, so every candidate matches and the depth map means nothing\n");
}

TEST_CASE("A calibration whose bases are given unturned by its rotation is read so, with a warning, and gives the same depth", "[cli]") {
    // the renderer writes the bases turned (lens_base_x at the rotation, 0.5 rad); the same file
    // with (1, 0) and (0.5, 0.866) describes the same lattice in its own frame (docs/calibration.md)
    const TempDir tmp("unturned_bases");
    const RenderedSceneFile r = render_scene_file(
        tmp, "width_px: 160\nheight_px: 128\ncamera: {diameter_px: 17.3, rotation_rad: 0.5}\nsurfaces: [{virtual_depth: 3}]\n");
    REQUIRE(r.result.status == 0);
    std::string calib = read_file(r.out + "/calibration.xml");
    const auto set_base = [&](const std::string& element, const std::string& x, const std::string& y) {
        const std::size_t at = calib.find("<" + element), from = calib.find("<x>", at), to = calib.find("</y>", at) + 4;
        REQUIRE(at != std::string::npos);
        calib.replace(from, to - from, "<x>" + x + "</x>\n    <y>" + y + "</y>");
    };
    set_base("lens_base_x", "1", "0");
    set_base("lens_base_y", "0.5", "0.866025403784");
    write_file(tmp / "unturned.xml", calib);
    const RunResult turned = run_plensim(tmp, depth_args(r.out + "/raw.png", r.out + "/calibration.xml", tmp / "turned"));
    const RunResult unturned = run_plensim(tmp, depth_args(r.out + "/raw.png", tmp / "unturned.xml", tmp / "out"));
    CHECK(turned.status == 0);
    CHECK(turned.err.empty());
    CHECK(unturned.status == 0);
    CHECK(unturned.err.find("plensim: warning: " + (tmp / "unturned.xml") + ":") == 0);
    CHECK(unturned.err.find(": lens_base_x and lens_base_y fit the lattice only unturned by its rotation (28.65 deg), so they are read "
                            "in the lattice's own frame; if the file gives them turned, its rotation is wrong\n") != std::string::npos);
    CHECK(read_file(tmp / "out/depth.pfm") == read_file(tmp / "turned/depth.pfm"));
}

TEST_CASE("A frame with a black area gets a warning naming the estimates whose census window is flat, and runs", "[cli]") {
    // The small scene with its left 40 of 160 columns black: the lenses there still search, and
    // their flat windows match at cost 0 (kernels/metrics.h flat_window_estimates)
    const TempDir tmp("black_area");
    const SmallScene s(tmp);
    cv::Mat grey = cv::imread(s.raw, cv::IMREAD_UNCHANGED);
    grey(cv::Rect(0, 0, 40, grey.rows)).setTo(cv::Scalar(0));
    REQUIRE(cv::imwrite(tmp / "black_left.png", grey));
    const RunResult r = run_plensim(tmp, depth_args(tmp / "black_left.png", s.calib, tmp / "out"));
    CHECK(r.status == 0);
    const nlohmann::json summary = nlohmann::json::parse(read_file(tmp / "out/summary.json"));
    const auto flat = summary["flat_window_estimates"].get<std::size_t>();
    const auto estimates = summary["metrics"]["valid_pixels"].get<std::size_t>();
    CHECK(100 * flat > estimates);
    char expected[512];
    std::snprintf(expected, sizeof expected,
                  "plensim: warning: %s: %zu of the %zu depth estimates (%.1f %%) come from pixels whose 5x5 census window holds one "
                  "grey level (a black border, an unlit area, a clipped highlight): their code matches any flat candidate, so these "
                  "depths are chance\n",
                  (tmp / "black_left.png").c_str(), flat, estimates, 100.0 * static_cast<double>(flat) / static_cast<double>(estimates));
    CHECK(r.err == expected);
}

TEST_CASE("run warns of the estimates whose census window is flat as depth does, and reports them", "[cli]") {
    const TempDir tmp("black_area_run");
    const SmallScene s(tmp);
    cv::Mat grey = cv::imread(s.raw, cv::IMREAD_UNCHANGED);
    grey(cv::Rect(0, 0, 40, grey.rows)).setTo(cv::Scalar(0));   // as in the test above
    REQUIRE(cv::imwrite(tmp / "black_left.png", grey));
    const RunResult r = run_plensim(tmp, "run --image " + quoted(tmp / "black_left.png") + " --calib " + quoted(s.calib) +
                                             " --out " + quoted(tmp / "out"));
    CHECK(r.status == 0);
    const nlohmann::json depth = nlohmann::json::parse(read_file(tmp / "out/report.json"))["depth"];
    const auto flat = depth["flat_window_estimates"].get<std::size_t>();
    CHECK(100 * flat > depth["metrics"]["valid_pixels"].get<std::size_t>());
    CHECK(r.err.find("plensim: warning: " + (tmp / "black_left.png") + ": " + std::to_string(flat) + " of the ") != std::string::npos);
}

TEST_CASE("A flat frame with a calibration that does not fit it is refused in one line, without the frame's warning", "[cli]") {
    const TempDir tmp("flat_frame_bad_calib");
    const SmallScene s(tmp);
    const cv::Mat grey = cv::imread(s.raw, cv::IMREAD_UNCHANGED);
    REQUIRE(cv::imwrite(tmp / "black.png", cv::Mat(grey.rows, grey.cols, CV_8UC1, cv::Scalar(0))));
    std::string calib = read_file(s.calib);
    REQUIRE(calib.find("17.300000000000</diameter>") != std::string::npos);
    calib.replace(calib.find("17.300000000000</diameter>"), 26, "1e300</diameter>");
    write_file(tmp / "c.xml", calib);
    for (const char* command : {"depth", "run", "check"}) {
        INFO(command);
        const RunResult r = run_plensim(tmp, std::string(command) + " --image " + quoted(tmp / "black.png") + " --calib " +
                                                 quoted(tmp / "c.xml") + (std::string(command) == "check" ? "" : " --out " + quoted(tmp / "out")));
        CHECK(r.status == 2);
        // the refusal alone: the warning would say the depth map means nothing, but there is none
        CHECK(r.err == "plensim: error: " + (tmp / "c.xml") + ":6: diameter 1e+300 px is more than the 160x128 image's shorter side: no micro-image fits in it\n");
    }
    CHECK_FALSE(fs::exists(tmp / "out"));
}

TEST_CASE("run --camera reports the object distances of its depth map, as depth does for the same arithmetic", "[cli]") {
    const TempDir tmp("camera_run");
    const SmallScene s(tmp);
    // f = 100 mm, b_Lm = 100 mm, b_Ls = 2.5 mm: every virtual depth >= 1 images beyond f (Eq. 9).
    write_file(tmp / "cam.yaml", "focal_length_mm: 100\nmla_to_main_lens_mm: 100\nmla_to_sensor_mm: 2.5\n");
    const std::string frame = " --image " + quoted(s.raw) + " --calib " + quoted(s.calib) + " --camera " + quoted(tmp / "cam.yaml");
    const RunResult r = run_plensim(tmp, "run" + frame + " --report-only --out " + quoted(tmp / "run"));
    REQUIRE(r.status == 0);
    CHECK(r.err.empty());
    const nlohmann::json report = nlohmann::json::parse(read_file(tmp / "run/report.json"));
    CHECK(report["input"]["camera"] == tmp / "cam.yaml");
    const nlohmann::json& ran = report["depth"]["object_distance"];
    CHECK(ran["estimates"].get<int>() > 0);
    CHECK(ran["image_within_focal_length"] == 0);
    // The final design divides in Q8.8 (configs/paper/07_hamm_distance.yaml): depth --fixed 8.8 is its golden model.
    const RunResult d = run_plensim(tmp, "depth" + frame + " --fixed 8.8 --out " + quoted(tmp / "depth"));
    REQUIRE(d.status == 0);
    CHECK(nlohmann::json::parse(read_file(tmp / "depth/summary.json"))["object_distance"] == ran);
}

TEST_CASE("Camera constants that image some depths within the focal length get a warning naming their file, and those are left out", "[cli]") {
    const TempDir tmp("camera_within_f");
    const SmallScene s(tmp);
    // b_m = 5 + v: below f = 10 mm for every v < 5, where Eq. 9 gives negative distances.
    write_file(tmp / "cam.yaml", "focal_length_mm: 10\nmla_to_main_lens_mm: 5\nmla_to_sensor_mm: 1\n");
    const RunResult r = run_plensim(tmp, depth_args(s.raw, s.calib, tmp / "out") + " --camera " + quoted(tmp / "cam.yaml"));
    CHECK(r.status == 0);
    CHECK(r.err.rfind("plensim: warning: " + (tmp / "cam.yaml") + ": ", 0) == 0);
    CHECK(r.err.find("put the main lens's image within its focal length (b_Lm + v b_Ls <= f_m = 10 mm)") != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    const nlohmann::json distances = nlohmann::json::parse(read_file(tmp / "out/summary.json"))["object_distance"];
    CHECK(distances["image_within_focal_length"].get<int>() > 0);
    // Left out, not lost: the two counts make up every estimate of the map (8536 on the small scene:
    // 3299 with a real object, 5237 within f), and a real object lies beyond f (1/a = 1/f - 1/b, b > f).
    const nlohmann::json metrics = nlohmann::json::parse(read_file(tmp / "out/summary.json"))["metrics"];
    CHECK(distances["estimates"].get<int>() + distances["image_within_focal_length"].get<int>() == metrics["valid_pixels"].get<int>());
    REQUIRE(distances["estimates"].get<int>() > 0);
    CHECK(distances["min_mm"].get<double>() > 10.0);
}

TEST_CASE("Fixed-point estimates that saturate beyond what the lens types' ranges predict are counted and warned of", "[cli]") {
    const TempDir tmp("saturated_measured");
    const SmallScene s(tmp);
    // Lens type 2's range ends at 7 instead of 100: Q3.5 (largest 7.96875) then holds every depth the
    // calibration admits, so no saturation is predicted, but with the ranges off (the default) the
    // search's estimates go beyond 8 and 2080 of the 8536 saturate (measured 2026-12-24).
    std::string calib = read_file(s.calib);
    REQUIRE(calib.find("<max>100.000000000000</max>") != std::string::npos);
    calib.replace(calib.find("<max>100.000000000000</max>"), 27, "<max>7</max>");
    write_file(tmp / "c.xml", calib);
    const RunResult d = run_plensim(tmp, depth_args(s.raw, tmp / "c.xml", tmp / "depth") + " --fixed 3.5");
    CHECK(d.status == 0);
    CHECK(d.err == "plensim: warning: --fixed: Q3.5: 2080 of 8536 depth estimates saturated at its largest virtual depth 7.96875; "
                   "more integer bits hold them\n");
    CHECK(nlohmann::json::parse(read_file(tmp / "depth/summary.json"))["saturated_estimates"] == 2080);
    // The simulated design divides as the golden model does: the same count, as a design note.
    const RunResult r = run_plensim(tmp, "run --image " + quoted(s.raw) + " --calib " + quoted(tmp / "c.xml") +
                                             " --set plen_module.algorithm.fixed_integer_bits=3 --set plen_module.algorithm.fixed_fraction_bits=5"
                                             " --report-only --out " + quoted(tmp / "run"));
    CHECK(r.status == 0);
    const nlohmann::json report = nlohmann::json::parse(read_file(tmp / "run/report.json"));
    CHECK(report["depth"]["saturated_estimates"] == 2080);
    REQUIRE(report["design_notes"].size() == 1);
    CHECK(report["design_notes"][0] == "<command line>: key 'plen_module.algorithm.fixed_integer_bits': Q3.5: 2080 of 8536 depth "
                                       "estimates saturated at its largest virtual depth 7.96875; more integer bits hold them");
}

TEST_CASE("A numeric option given a word says which numbers it takes", "[cli]") {
    const TempDir tmp("numeric_option");
    // CLI::Range said "Value abc not in range 9 to 16"
    const RunResult r = run_plensim(tmp, "depth --sample-bits abc --out " + quoted(tmp / "out"));
    CHECK(r.status == 2);
    CHECK(r.err == "plensim: error: --sample-bits: expected an integer in [9, 16], got 'abc' (see --help)\n");
    // NaN passes every range compare; the validator refuses it
    const RunResult nan = run_plensim(tmp, "depth --l-max nan --out " + quoted(tmp / "out"));
    CHECK(nan.err == "plensim: error: --l-max: expected a number in [1, 8], got 'nan' (see --help)\n");
    CHECK_FALSE(fs::exists(tmp / "out"));
}

TEST_CASE("An empty input path (an unset shell variable) is an error, not a run without that input", "[cli]") {
    const TempDir tmp("empty_path");
    for (const char* option : {"--image", "--calib", "--truth", "--camera"}) {
        const RunResult r = run_plensim(tmp, std::string("depth ") + option + " '' --out " + quoted(tmp / "out"));
        CHECK(r.status == 2);
        CHECK(r.err == std::string("plensim: error: ") + option + ": an empty path names no file (see --help)\n");
    }
    CHECK_FALSE(fs::exists(tmp / "out"));
}

TEST_CASE("plensim render small writes raw.png, calibration.xml, truth.pfm and scene.json", "[cli]") {
    const TempDir tmp("render");
    const std::string out = tmp / "scene";
    const RunResult r = run_plensim(tmp, "render small --out " + quoted(out));
    INFO("stderr: " << r.err);
    REQUIRE(r.status == 0);
    CHECK(r.err.empty());
    for (const char* name : {"raw.png", "calibration.xml", "truth.pfm", "scene.json"})
        CHECK(fs::is_regular_file(fs::path(out) / name));
    // The small scene is 160x128 (docs/synthetic-camera.md, built-in scenes).
    const GreyImage raw = read_grey_image(out + "/raw.png");
    CHECK(raw.width == 160);
    CHECK(raw.height == 128);
    const DepthMap truth = read_pfm(out + "/truth.pfm");
    CHECK(truth.width == 160);
    CHECK(truth.height == 128);
}

TEST_CASE("plensim render that cannot write a file (a full disk) keeps the earlier scene in the directory whole", "[cli]") {
    const TempDir tmp("render_full");
    const std::string out = tmp / "scene";
    REQUIRE(run_plensim(tmp, "render r5_default --out " + quoted(out)).status == 0);
    // A file size limit of 40 KiB with SIGXFSZ ignored makes a write fail as on a full disk: the
    // small scene's 80 KiB truth.pfm cannot be written (its raw.png and calibration.xml could).
    const RunResult r = plensim::test::run_plensim_file_limited(tmp, 40, {"render", "small", "--out", out});
    CHECK(r.status == 2);
    CHECK(r.err == "plensim: error: " + out + "/truth.pfm: write failed: File too large\n");   // EFBIG
    // every file is still the 512 x 512 r5_default scene's, and no temporary file is left
    CHECK(read_grey_image(out + "/raw.png").width == 512);
    CHECK(read_pfm(out + "/truth.pfm").width == 512);
    CHECK(std::distance(fs::directory_iterator(out), fs::directory_iterator()) == 4);
}

TEST_CASE("plensim render ended by SIGXFSZ mid-write leaves no partial file beside the earlier scene", "[cli]") {
    // The signal's default action ended the process with raw.png.partial.<pid> and the others
    // still in the directory; they are now removed as a Ctrl-C's would be.
    const TempDir tmp("render_sigxfsz");
    const std::string out = tmp / "scene";
    REQUIRE(run_plensim(tmp, "render r5_default --out " + quoted(out)).status == 0);
    const RunResult r = plensim::test::run_plensim_file_limited(tmp, 40, {"render", "small", "--out", out}, /*ignore_sigxfsz=*/false);
    CHECK(r.status == 128 + SIGXFSZ);
    for (const auto& entry : fs::directory_iterator(out)) CHECK(entry.path().filename().string().find(".partial.") == std::string::npos);
    CHECK(read_pfm(out + "/truth.pfm").width == 512);   // the earlier scene, whole
}

TEST_CASE("plensim depth ended by SIGXFSZ mid-write leaves no partial file beside the earlier map", "[cli]") {
    const TempDir tmp("depth_sigxfsz");
    REQUIRE(run_plensim(tmp, "render small --out " + quoted(tmp / "small")).status == 0);
    const std::string out = tmp / "out";
    REQUIRE(run_plensim(tmp, depth_args(tmp / "small/raw.png", tmp / "small/calibration.xml", out)).status == 0);
    const std::string earlier = read_file(out + "/summary.json");
    const RunResult r = plensim::test::run_plensim_file_limited(
        tmp, 40, {"depth", "--image", tmp / "small/raw.png", "--calib", tmp / "small/calibration.xml", "--out", out},
        /*ignore_sigxfsz=*/false);
    CHECK(r.status == 128 + SIGXFSZ);   // depth.pfm is 80 KiB
    for (const auto& entry : fs::directory_iterator(out)) CHECK(entry.path().filename().string().find(".partial.") == std::string::npos);
    CHECK(read_file(out + "/summary.json") == earlier);
}

TEST_CASE("plensim render warns when part of the truth lies below virtual depth 1, and still writes the scene", "[cli]") {
    // One plane at v = 0.8 fills the frame: every pixel with a truth value sees it, and a point at
    // v < 1 lies in one micro-image only (docs/synthetic-camera.md), so 100.0 % down to 0.8.
    const TempDir tmp("render_below_one");
    const auto [scene, out, r] =
        render_scene_file(tmp, "width_px: 160\nheight_px: 128\ncamera: {diameter_px: 23.2}\nsurfaces: [{virtual_depth: 0.8}]\n");
    CHECK(r.status == 0);
    CHECK(r.err == "plensim: warning: " + scene +
                       ": 100.0 % of the pixels with a truth value see a virtual depth below 1 (down to 0.8), which lies "
                       "in one micro-image only: no depth can be estimated there\n");
    CHECK(fs::is_regular_file(fs::path(out) / "truth.pfm"));
}

TEST_CASE("plensim render's below-1 warning keeps its whole line for a scene of a long path", "[cli]") {
    // A 200-character directory: the line was cut at 255 bytes, without its line end.
    const TempDir tmp("render_below_one_long");
    const std::string dir = tmp / std::string(200, 'd');
    fs::create_directories(dir);
    const std::string scene = dir + "/scene.yaml";
    write_file(scene, "width_px: 160\nheight_px: 128\ncamera: {diameter_px: 23.2}\nsurfaces: [{virtual_depth: 0.8}]\n");
    const RunResult r = run_plensim(tmp, "render " + quoted(scene) + " --out " + quoted(tmp / "out"));
    CHECK(r.status == 0);
    CHECK(r.err == "plensim: warning: " + scene +
                       ": 100.0 % of the pixels with a truth value see a virtual depth below 1 (down to 0.8), which lies "
                       "in one micro-image only: no depth can be estimated there\n");
}

TEST_CASE("A calibration whose diameter or offset does not fit the image names the line of that element", "[cli]") {
    const TempDir tmp("calib_misfit");
    const SmallScene small(tmp);
    const std::string xml = read_file(small.calib);
    auto refused = [&](const std::string& from, const std::string& to) {
        std::string edited = xml;
        REQUIRE(edited.find(from) != std::string::npos);
        edited.replace(edited.find(from), from.size(), to);
        write_file(tmp / "c.xml", edited);
        const RunResult r = run_plensim(tmp, depth_args(small.raw, tmp / "c.xml", tmp / "out"));
        CHECK(r.status == 2);
        CHECK_FALSE(fs::exists(tmp / "out"));
        return r.err;
    };
    // the small scene's calibration.xml: <offset> opens at line 2, <diameter> is line 6
    CHECK(refused("17.300000000000</diameter>", "1e300</diameter>") ==
          "plensim: error: " + (tmp / "c.xml") + ":6: diameter 1e+300 px is more than the 160x128 image's shorter side: no micro-image fits in it\n");
    // 9000000 before the offset's 1.7: 9e6 px, farther than any sensor is wide, so no crop of one
    CHECK(refused("<x>", "<x>9000000").find("c.xml:2: offset (9") != std::string::npos);
    CHECK(refused("<x>", "<x>9000000").find(") px: a coordinate beyond +-1e+06 px puts lens (0,0) farther from the centre of the 160x128 image") !=
          std::string::npos);
}

TEST_CASE("A lens border that leaves no pixel of any micro-image valid is an error naming its line, not an empty depth map", "[cli]") {
    const TempDir tmp("calib_border");
    const SmallScene small(tmp);
    std::string xml = read_file(small.calib);
    // 17.3 px lenses: a border of 8.649 px leaves a radius r_L - b_mu of 0.001 px (Eq. 12), at line 8
    const std::string border = "1.000000000000</lens_border>";
    REQUIRE(xml.find(border) != std::string::npos);
    xml.replace(xml.find(border), border.size(), "8.649</lens_border>");
    write_file(tmp / "c.xml", xml);
    const RunResult r = run_plensim(tmp, depth_args(small.raw, tmp / "c.xml", tmp / "out"));
    CHECK(r.status == 2);
    CHECK(r.err == "plensim: error: " + (tmp / "c.xml") +
                       ":8: lens_border 8.649 px leaves micro-images of radius r_L - b_mu = 0.001 px (Eq. 12), which hold no "
                       "pixel centre: the depth map would be empty\n");
    CHECK_FALSE(fs::exists(tmp / "out"));
}

TEST_CASE("plensim render of a scene whose micro-images do not fit the image is a one-line error and writes nothing", "[cli]") {
    // A 36 px micro-image does not fit 16 rows: plensim run would refuse the rendered frame.
    const TempDir tmp("render_misfit");
    const auto [scene, out, r] =
        render_scene_file(tmp, "width_px: 199\nheight_px: 16\ncamera: {diameter_px: 36}\nsurfaces: [{virtual_depth: 3}]\n");
    CHECK(r.status == 2);
    CHECK(r.err.find(scene) != std::string::npos);
    CHECK(r.err.find("diameter 36 px is more than the 199x16 image's shorter side") != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK_FALSE(fs::exists(out));
}

#if !defined(__SANITIZE_ADDRESS__)   // AddressSanitizer cannot start under an address-space limit
TEST_CASE("plensim render of a frame larger than the memory it may use is refused before the work, writing nothing", "[cli]") {
    // 4096 x 4096 px x 13 B = 208 MiB; under a 390 MiB address-space limit, of which the process's
    // mapped libraries already take most, it cannot be rendered (without a limit the kernel's OOM
    // killer would have ended the process part-way)
    const TempDir tmp("render_memory");
    const std::string scene = tmp / "large.yaml";
    write_file(scene, "width_px: 4096\nheight_px: 4096\ncamera: {diameter_px: 23.2}\nsurfaces: [{virtual_depth: 3}]\n");
    const std::string out = tmp / "scene";
    const RunResult r = run_executable(tmp, "/bin/sh",
                                       "-c " + quoted("ulimit -v 400000 && exec \"$0\" render \"$1\" --out \"$2\"") + " " +
                                           quoted(PLENSIM_EXE) + " " + quoted(scene) + " " + quoted(out));
    INFO("stderr: " << r.err);
    CHECK(r.status == 2);
    CHECK(r.err.find(scene + ": rendering 4096 x 4096 px needs about 208 MiB of memory") != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK_FALSE(fs::exists(out));
}
#endif

TEST_CASE("plensim render small renders the built-in scene even where a directory named small exists", "[cli]") {
    // A directory is not a scene file, so the name can only mean the built-in scene.
    const TempDir tmp("render_cwd");
    fs::create_directories(tmp.path / "small");
    const std::string out = tmp / "scene";
    const RunResult r = run_plensim(tmp, "render small --out " + quoted(out), tmp.path.string());
    INFO("stderr: " << r.err);
    CHECK(r.status == 0);
    CHECK(fs::is_regular_file(fs::path(out) / "raw.png"));
}

TEST_CASE("plensim render of a device is refused as no regular file, not as an unknown built-in scene", "[cli]") {
    const TempDir tmp("render_device");
    const RunResult r = run_plensim(tmp, "render /dev/null --out " + quoted(tmp / "out"));
    CHECK(r.status == 2);
    CHECK(r.err == "plensim: error: /dev/null: is not a regular file (a device or FIFO); the scene file must be one\n");
    CHECK_FALSE(fs::exists(tmp / "out"));
}

TEST_CASE("plensim depth on a rendered scene exits 0 and writes depth.pfm, depth.png and summary.json", "[cli]") {
    const TempDir tmp("depth_ok");
    const std::string scene = tmp / "scene", out = tmp / "out";
    REQUIRE(run_plensim(tmp, "render small --out " + quoted(scene)).status == 0);
    const RunResult r = run_plensim(tmp, depth_args(scene + "/raw.png", scene + "/calibration.xml", out) +
                                             " --truth " + quoted(scene + "/truth.pfm"));
    INFO("stderr: " << r.err);
    REQUIRE(r.status == 0);
    CHECK(r.err.empty());

    const DepthMap depth = read_pfm(out + "/depth.pfm");
    CHECK(depth.width == 160);
    CHECK(depth.height == 128);
    CHECK(std::count_if(depth.data.begin(), depth.data.end(), [](float v) { return v > 0.0f; }) > 0);

    const cv::Mat png = cv::imread(out + "/depth.png", cv::IMREAD_COLOR);
    REQUIRE_FALSE(png.empty());
    CHECK(png.cols >= 160);
    CHECK(png.rows > 128);   // the map plus the scale bar below it

    const nlohmann::json summary = nlohmann::json::parse(read_file(out + "/summary.json"));
    REQUIRE(summary.contains("metrics"));
    CHECK(summary["metrics"]["bad_pixel_rate_percent"].is_number());
    CHECK(summary["metrics"]["density"].is_number());
    CHECK(summary.contains("work"));
    CHECK(summary["work"]["pixels_searched"].is_number());
    REQUIRE(summary.contains("timing_ms"));
    CHECK(summary["timing_ms"]["total"].is_number());
    CHECK(summary["timing_ms"]["total"].get<double>() >= 0.0);
}

TEST_CASE("plensim depth --always-searched 1.5 stops pixels after the two l_n = 1 targets", "[cli]") {
    // By default l_n = 1 and sqrt3 (2 + 2 targets) are always searched, so no valid pixel visits
    // fewer than 4 targets; with 1.5 a pixel without a match at l_n = 1 stops after 2.
    const TempDir tmp("depth_always");
    const SmallScene s(tmp);
    const RunResult a = run_plensim(tmp, depth_args(s.raw, s.calib, tmp / "default"));
    const RunResult b = run_plensim(tmp, depth_args(s.raw, s.calib, tmp / "strict") + " --always-searched 1.5");
    REQUIRE(a.status == 0);
    REQUIRE(b.status == 0);
    const nlohmann::json wa = nlohmann::json::parse(read_file(tmp / "default/summary.json"));
    const nlohmann::json wb = nlohmann::json::parse(read_file(tmp / "strict/summary.json"));
    CHECK(wa["params"]["always_searched_max_distance"].get<double>() == 1.75);
    CHECK(wb["params"]["always_searched_max_distance"].get<double>() == 1.5);
    const std::vector<int> ha = wa["work"]["targets_visited_histogram"].get<std::vector<int>>();
    const std::vector<int> hb = wb["work"]["targets_visited_histogram"].get<std::vector<int>>();
    REQUIRE(ha.size() > 4);
    REQUIRE(hb.size() > 4);
    CHECK(ha[2] == 0);
    CHECK(hb[2] > 0);
}

TEST_CASE("plensim depth writes the golden model's depth map and its metrics", "[cli]") {
    const TempDir tmp("depth_golden");
    const SmallScene s(tmp);
    const std::string out = tmp / "out";
    const RunResult r = run_plensim(tmp, depth_args(s.raw, s.calib, out) + " --truth " + quoted(s.truth));
    INFO("stderr: " << r.err);
    REQUIRE(r.status == 0);

    // Same input in-process with the default parameters (the CLI's defaults are AlgorithmParams{}).
    const GreyImage image = read_grey_image(s.raw);
    const Calibration calib = read_calibration_xml(s.calib);
    const DepthMap truth = read_pfm(s.truth);
    const GoldenResult golden = run_golden_model(image, calib, AlgorithmParams{});
    CHECK(read_pfm(out + "/depth.pfm") == golden.depth);

    const DepthMetrics m = compute_metrics(golden.depth, golden.geometry.valid, &truth);
    const nlohmann::json summary = nlohmann::json::parse(read_file(out + "/summary.json"));
    CHECK(summary["metrics"]["valid_pixels"].get<std::size_t>() == m.valid_pixels);
    CHECK(summary["metrics"]["bad_pixel_rate_percent"].get<double>() == Approx(m.bad_pixel_rate_percent));
    CHECK(summary["metrics"]["density"].get<double>() == Approx(m.density));
}

TEST_CASE("plensim depth --census-neighbourhood micro_image gives the golden model's masked-census depth map", "[cli]") {
    const TempDir tmp("depth_masked");
    const SmallScene s(tmp);
    const std::string out = tmp / "out";
    const RunResult r = run_plensim(tmp, depth_args(s.raw, s.calib, out) + " --census-neighbourhood micro_image");
    INFO("stderr: " << r.err);
    REQUIRE(r.status == 0);
    AlgorithmParams masked;
    masked.census_neighbourhood = CensusNeighbourhood::micro_image;
    const GoldenResult golden = run_golden_model(read_grey_image(s.raw), read_calibration_xml(s.calib), masked);
    CHECK(read_pfm(out + "/depth.pfm") == golden.depth);
    const nlohmann::json summary = nlohmann::json::parse(read_file(out + "/summary.json"));
    CHECK(summary["params"]["census_neighbourhood"] == "micro_image");
}

TEST_CASE("An unknown --census-neighbourhood is a one-line error naming the option, exit status 2", "[cli]") {
    const TempDir tmp("depth_badneigh");
    const RunResult r = refused_depth_options(tmp, "--census-neighbourhood lens");
    CHECK(r.err.find("--census-neighbourhood") != std::string::npos);
}

TEST_CASE("An even or too large --window is a one-line error naming the option and the allowed sizes", "[cli]") {
    const TempDir tmp("depth_badwindow");
    const RunResult r = refused_depth_options(tmp, "--window 9");
    CHECK(r.err.find("--window") != std::string::npos);
    CHECK(r.err.find("{3,5,7}") != std::string::npos);
    const TempDir even("depth_evenwindow");
    const RunResult r4 = refused_depth_options(even, "--window 4");
    CHECK(r4.err.find("--window") != std::string::npos);
    CHECK(r4.err.find("{3,5,7}") != std::string::npos);
}

TEST_CASE("A --match-threshold above the census code's bits is a one-line error giving the bits of the window", "[cli]") {
    const TempDir tmp("depth_badthreshold");
    const RunResult r = refused_depth_options(tmp, "--window 3 --match-threshold 9");
    // a 3 x 3 census code has 8 bits (every window pixel but the centre)
    CHECK(r.err == "plensim: error: --match-threshold: expected an integer in [0, 8] (the bits of a 3 x 3 census code), got '9'\n");
}

TEST_CASE("A --threads of 0 is a one-line error naming the option and its range", "[cli]") {
    const TempDir tmp("depth_badthreads");
    const RunResult r = refused_depth_options(tmp, "--threads 0");
    CHECK(r.err.find("--threads") != std::string::npos);
    CHECK(r.err.find("expected an integer in [1, 256], got '0'") != std::string::npos);
}

TEST_CASE("The --fixed option takes two whole numbers I.F and nothing else: 8.8x or an empty value is a one-line error", "[cli]") {
    const TempDir tmp("fixedspec");
    const SmallScene s(tmp);
    // '' is no format either: an empty --fixed is not float32 (the default when --fixed is not given)
    for (const char* spec : {"8.8x", "8", "8.8.8", ""}) {
        const RunResult r = run_plensim(tmp, depth_args(s.raw, s.calib, tmp / "out") + " --fixed '" + spec + "'");
        CHECK(r.status == 2);
        CHECK(r.err == "plensim: error: --fixed: expected I.F, e.g. 8.8, got '" + std::string(spec) + "'\n");
    }
    CHECK_FALSE(fs::exists(tmp / "out/depth.pfm"));
}

TEST_CASE("The --fixed option names itself when its widths are out of range: 0.8 and 20.20 are one-line errors", "[cli]") {
    // They were said as "algorithm parameters: fixed point needs ...", without the option.
    const TempDir tmp("fixedrange");
    const SmallScene s(tmp);
    // 2147483647.1 wrapped the sum of the widths negative and ran with 0 estimates.
    for (const char* spec : {"0.8", "20.20", "2147483647.1", "1.2147483647"}) {
        const RunResult r = run_plensim(tmp, depth_args(s.raw, s.calib, tmp / "out") + " --fixed " + spec);
        CHECK(r.status == 2);
        CHECK(r.err == "plensim: error: --fixed: expected I.F with I >= 1 integer bits and I + F <= 30, got '" + std::string(spec) + "'\n");
    }
    CHECK_FALSE(fs::exists(tmp / "out/depth.pfm"));
}

TEST_CASE("A 3-channel colour PNG of the raw image gives the same depth map as the grey one", "[cli]") {
    const TempDir tmp("colour");
    const SmallScene s(tmp);
    const cv::Mat grey = cv::imread(s.raw, cv::IMREAD_UNCHANGED);
    REQUIRE(grey.type() == CV_8UC1);
    cv::Mat colour;
    cv::cvtColor(grey, colour, cv::COLOR_GRAY2BGR);   // R = G = B: BT.601 grey conversion gives back the value
    REQUIRE(colour.channels() == 3);
    const std::string colour_png = tmp / "colour.png";
    REQUIRE(cv::imwrite(colour_png, colour));

    const std::string out_grey = tmp / "out_grey", out_colour = tmp / "out_colour";
    REQUIRE(run_plensim(tmp, depth_args(s.raw, s.calib, out_grey)).status == 0);
    const RunResult r = run_plensim(tmp, depth_args(colour_png, s.calib, out_colour));
    INFO("stderr: " << r.err);
    REQUIRE(r.status == 0);
    CHECK(read_pfm(out_colour + "/depth.pfm") == read_pfm(out_grey + "/depth.pfm"));
}

TEST_CASE("A 16-bit PNG of the raw image gives the same depth map as the 8-bit one", "[cli]") {
    const TempDir tmp("sixteen");
    const SmallScene s(tmp);
    const cv::Mat grey = cv::imread(s.raw, cv::IMREAD_UNCHANGED);
    REQUIRE(grey.type() == CV_8UC1);
    cv::Mat wide;
    grey.convertTo(wide, CV_16U, 257.0);   // 8 -> 16 bit full scale; read_grey_image scales back by 1/257
    const std::string png16 = tmp / "raw16.png";
    REQUIRE(cv::imwrite(png16, wide));
    REQUIRE(cv::imread(png16, cv::IMREAD_UNCHANGED).depth() == CV_16U);

    const std::string out8 = tmp / "out8", out16 = tmp / "out16";
    REQUIRE(run_plensim(tmp, depth_args(s.raw, s.calib, out8)).status == 0);
    const RunResult r = run_plensim(tmp, depth_args(png16, s.calib, out16));
    INFO("stderr: " << r.err);
    REQUIRE(r.status == 0);
    CHECK(read_pfm(out16 + "/depth.pfm") == read_pfm(out8 + "/depth.pfm"));
}

TEST_CASE("plensim depth --bayer rggb on a colour sensor's mosaic gives the depth map of that mosaic demosaiced to grey", "[cli]") {
    // The small scene seen through an RGGB filter array of a warm-lit grey scene (R 0.5, G 1, B 0.8
    // of the grey value); OpenCV's demosaicing to grey is the reference the option must equal.
    const TempDir tmp("bayer");
    const SmallScene s(tmp);
    const cv::Mat grey = cv::imread(s.raw, cv::IMREAD_UNCHANGED);
    REQUIRE(grey.type() == CV_8UC1);
    cv::Mat mosaic = grey.clone();
    for (int y = 0; y < mosaic.rows; y += 2)
        for (int x = 0; x < mosaic.cols; x += 2) {
            mosaic.at<std::uint8_t>(y, x) = cv::saturate_cast<std::uint8_t>(0.5 * grey.at<std::uint8_t>(y, x));
            if (y + 1 < mosaic.rows && x + 1 < mosaic.cols)
                mosaic.at<std::uint8_t>(y + 1, x + 1) = cv::saturate_cast<std::uint8_t>(0.8 * grey.at<std::uint8_t>(y + 1, x + 1));
        }
    cv::Mat demosaiced;
    cv::cvtColor(mosaic, demosaiced, cv::COLOR_BayerRGGB2GRAY);
    const std::string mosaic_png = tmp / "mosaic.png", demosaiced_png = tmp / "demosaiced.png";
    REQUIRE(cv::imwrite(mosaic_png, mosaic));
    REQUIRE(cv::imwrite(demosaiced_png, demosaiced));

    const std::string out_bayer = tmp / "out_bayer", out_grey = tmp / "out_grey";
    const RunResult r = run_plensim(tmp, depth_args(mosaic_png, s.calib, out_bayer) + " --bayer RGGB");
    INFO("stderr: " << r.err);
    REQUIRE(r.status == 0);
    REQUIRE(run_plensim(tmp, depth_args(demosaiced_png, s.calib, out_grey)).status == 0);
    CHECK(read_pfm(out_bayer + "/depth.pfm") == read_pfm(out_grey + "/depth.pfm"));
    const RunResult plain = run_plensim(tmp, depth_args(mosaic_png, s.calib, tmp / "out_plain"));   // the mosaic as grey
    REQUIRE(plain.status == 0);
    CHECK_FALSE(read_pfm(tmp / "out_plain/depth.pfm") == read_pfm(out_bayer + "/depth.pfm"));
}

// ---------------------------------------------------------------------------------------------
// Bad input: status 2, one line naming the file, nothing written.

TEST_CASE("Giving --bayer without --image is a one-line error: the embedded scene is grey", "[cli]") {
    const TempDir tmp("bayer_no_image");
    CHECK(refused_command_line(tmp, "depth --bayer rggb") == "plensim: error: --bayer rggb needs --image (the embedded scene is grey)\n");
}

TEST_CASE("An unknown --bayer pattern is a one-line error listing the patterns", "[cli]") {
    const TempDir tmp("bayer_unknown");
    const RunResult r = refused_depth_options(tmp, "--bayer rgbg");
    CHECK(r.err.find("--bayer: rgbg not in {none,rggb,bggr,grbg,gbrg}") != std::string::npos);
}

TEST_CASE("A missing image file is a one-line input error naming it", "[cli]") {
    const TempDir tmp("missing_image");
    const SmallScene s(tmp);
    const std::string out = tmp / "out";
    const RunResult r = run_plensim(tmp, depth_args(tmp / "no_such_raw.png", s.calib, out));
    check_input_error(r, "no_such_raw.png", out);
}

TEST_CASE("Random bytes named .png are a one-line input error naming the file", "[cli]") {
    const TempDir tmp("random_png");
    const SmallScene s(tmp);
    std::mt19937 rng(7);
    std::string bytes(4096, '\0');
    for (char& c : bytes) c = static_cast<char>(rng() & 0xFF);
    const std::string corrupt = tmp / "random_bytes.png";
    write_file(corrupt, bytes);
    const std::string out = tmp / "out";
    check_input_error(run_plensim(tmp, depth_args(corrupt, s.calib, out)), "random_bytes.png", out);
}

TEST_CASE("A truncated PNG is a one-line input error naming the file", "[cli]") {
    // A real PNG cut after 3000 bytes: valid signature and header, image data missing.
    const TempDir tmp("truncated_png");
    const SmallScene s(tmp);
    const std::string png = read_file(s.raw);
    REQUIRE(png.size() > 3000);
    const std::string truncated = tmp / "truncated_raw.png";
    write_file(truncated, png.substr(0, 3000));
    const std::string out = tmp / "out";
    check_input_error(run_plensim(tmp, depth_args(truncated, s.calib, out)), "truncated_raw.png", out);
}

TEST_CASE("A 32-bit float TIFF is a one-line input error naming the file and the bit depth", "[cli]") {
    const TempDir tmp("float_tiff");
    const SmallScene s(tmp);
    cv::Mat f(128, 160, CV_32FC1, cv::Scalar(0.5));
    const std::string tiff = tmp / "raw_float32.tiff";
    REQUIRE(cv::imwrite(tiff, f));
    REQUIRE(cv::imread(tiff, cv::IMREAD_UNCHANGED).depth() == CV_32F);
    const std::string out = tmp / "out";
    const RunResult r = run_plensim(tmp, depth_args(tiff, s.calib, out));
    check_input_error(r, "raw_float32.tiff", out);
    CHECK(r.err.find("bit depth") != std::string::npos);
}

TEST_CASE("A calibration XML missing a field is an input error naming the file, the line and the field", "[cli]") {
    // Remove <max> of lens_type id=2's depth_range: the error is located at its parent <depth_range>.
    const TempDir tmp("xml_missing");
    const SmallScene s(tmp);
    std::string xml = read_file(s.calib);
    const std::size_t type2 = xml.find("<lens_type id=\"2\">");
    REQUIRE(type2 != std::string::npos);
    const std::size_t max_begin = xml.find("<max>", type2);
    REQUIRE(max_begin != std::string::npos);
    const std::size_t line_begin = xml.rfind('\n', max_begin) + 1;
    const std::size_t line_end = xml.find('\n', max_begin) + 1;
    xml.erase(line_begin, line_end - line_begin);
    const int expected_line = line_of(xml, "<depth_range", type2);
    const std::string calib = tmp / "no_max.xml";
    write_file(calib, xml);

    const std::string out = tmp / "out";
    const RunResult r = run_plensim(tmp, depth_args(s.raw, calib, out));
    check_input_error(r, "no_max.xml:" + std::to_string(expected_line) + ":", out);
    CHECK(r.err.find("max") != std::string::npos);
}

TEST_CASE("A calibration XML with diameter -3 is an input error naming the file and the line", "[cli]") {
    const TempDir tmp("xml_diameter");
    const SmallScene s(tmp);
    const std::string xml = replace_element_text(read_file(s.calib), "<diameter units=\"pix\">", "-3");
    const int expected_line = line_of(xml, "<diameter");
    const std::string calib = tmp / "negative_diameter.xml";
    write_file(calib, xml);
    const std::string out = tmp / "out";
    const RunResult r = run_plensim(tmp, depth_args(s.raw, calib, out));
    check_input_error(r, "negative_diameter.xml:" + std::to_string(expected_line) + ":", out);
    CHECK(r.err.find("diameter") != std::string::npos);
}

TEST_CASE("A calibration whose lens_base_x is not a lattice direction is an input error naming the file", "[cli]") {
    // The small scene has rotation 0.05 rad: lattice directions at 2.9 + k*60 deg. (0.7071, 0.7071) is
    // 45 deg, 12.1 deg from the nearest one: more than the 10 deg docs/calibration.md allows.
    const TempDir tmp("xml_bases");
    const SmallScene s(tmp);
    const std::string open_x = "<lens_base_x units=\"lens\">";
    std::string xml = read_file(s.calib);
    const std::size_t base = xml.find(open_x);
    REQUIRE(base != std::string::npos);
    xml = replace_element_text(xml, "<x>", "0.707106781187", base);
    xml = replace_element_text(xml, "<y>", "0.707106781187", base);
    const std::string calib = tmp / "bad_bases.xml";
    write_file(calib, xml);
    const std::string out = tmp / "out";
    const RunResult r = run_plensim(tmp, depth_args(s.raw, calib, out));
    check_input_error(r, "bad_bases.xml", out);
    CHECK(r.err.find("lens_base_x") != std::string::npos);
}

TEST_CASE("A calibration whose micro-image is taller than the image is an input error naming it", "[cli]") {
    // diameter 130 px > 128, the small image's height (docs/calibration.md, fitting).
    const TempDir tmp("xml_fit");
    const SmallScene s(tmp);
    const std::string calib = tmp / "huge_lenses.xml";
    write_file(calib, replace_element_text(read_file(s.calib), "<diameter units=\"pix\">", "130.0"));
    const std::string out = tmp / "out";
    const RunResult r = run_plensim(tmp, depth_args(s.raw, calib, out));
    check_input_error(r, "huge_lenses.xml", out);
    CHECK(r.err.find("diameter 130 px is more than the 160x128 image's shorter side") != std::string::npos);
}

TEST_CASE("A ground-truth PFM of the wrong size is an input error naming it and both sizes", "[cli]") {
    const TempDir tmp("truth_size");
    const SmallScene s(tmp);
    const std::string truth = tmp / "truth_80x64.pfm";
    write_pfm(truth, DepthMap(80, 64, 2.0f));
    const std::string out = tmp / "out";
    const RunResult r = run_plensim(tmp, depth_args(s.raw, s.calib, out) + " --truth " + quoted(truth));
    check_input_error(r, "truth_80x64.pfm", out);
    CHECK(r.err.find("80x64") != std::string::npos);
    CHECK(r.err.find("160x128") != std::string::npos);
}

TEST_CASE("Giving --image without --calib is an input error naming the image and the missing option", "[cli]") {
    const TempDir tmp("no_calib");
    const SmallScene s(tmp);
    const std::string out = tmp / "out";
    const RunResult r = run_plensim(tmp, "depth --image " + quoted(s.raw) + " --out " + quoted(out));
    check_input_error(r, "raw.png", out);
    CHECK(r.err.find("--calib") != std::string::npos);
}
