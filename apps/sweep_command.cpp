// plensim sweep / plensim merge: design-space sweeps over config keys (docs/sweeps.md,
// docs/cluster.md). Each point is a `plensim run` child process (SystemC elaborates once per
// process); results stream crash-safe to DIR/results.{csv,jsonl}; a rerun resumes.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "apps/cli_checks.h"
#include "kernels/json_text.h"
#include "apps/commands.h"
#include "apps/frame_input.h"
#include "kernels/scenes.h"
#include "kernels/synth_camera.h"
#include "apps/sweep/dir_lock.h"
#include "apps/sweep/identity.h"
#include "apps/sweep/points.h"
#include "apps/sweep/report.h"
#include "apps/sweep/results.h"
#include "apps/sweep/runner.h"
#include "apps/sweep/spec.h"
#include "kernels/errors.h"
#include "kernels/functional_cache.h"
#include "kernels/image_io.h"
#include "model/config/config.h"
#include "model/system/plen_system.h"
#include "plensim_source_fingerprint.h"   // generated (cmake/source_fingerprint.cmake)

namespace plensim::app {

namespace {

namespace fs = std::filesystem;
using sweep::Row;

std::string absolute_from(const fs::path& base_dir, const std::string& p) {
    if (p.empty()) return p;
    const fs::path path(p);
    return (path.is_absolute() ? path : base_dir / path).lexically_normal().string();
}

// The model fingerprint a sweep's rows were computed with, from its sweep.json ("" when it names
// none: a directory written before fingerprints existed).
std::string recorded_sources(const nlohmann::ordered_json& sweep_json) {
    if (!sweep_json.is_object() || !sweep_json.contains("plensim_sources") || !sweep_json["plensim_sources"].is_string())
        return "";
    return sweep_json["plensim_sources"].get<std::string>();
}
// DIR/sweep.json; a discarded value when it is missing or not JSON.
nlohmann::ordered_json read_sweep_json(const fs::path& dir) {
    std::ifstream in(dir / "sweep.json", std::ios::binary);
    return in ? nlohmann::ordered_json::parse(in, nullptr, false) : nlohmann::ordered_json(nlohmann::ordered_json::value_t::discarded);
}

// Rows of another build of plensim are not this build's results (the model may have changed), so
// a directory that holds any is resumed only by the build that wrote them. Checked before anything
// in the directory is touched.
void check_same_build(const fs::path& dir) {
    std::error_code ec;
    if (fs::file_size(dir / "results.jsonl", ec) == 0 || ec) return;   // nothing to resume
    const nlohmann::ordered_json meta = read_sweep_json(dir);
    if (!meta.is_object())
        throw InputError(located((dir / "sweep.json").string(), 0,
                                 "missing or not valid JSON, so the rows in results.jsonl cannot be resumed; use another "
                                 "--out, or delete the directory to run the sweep again"));
    const std::string recorded = recorded_sources(meta);
    if (recorded == build::kModelSources) return;
    throw InputError(located(dir.string(), 0,
                             "holds results of another plensim build (sources " + (recorded.empty() ? "unrecorded" : recorded) +
                                 ", this build " + build::kModelSources +
                                 "); use another --out, or delete the directory to run the sweep again"));
}

// A point's configuration: the base design with the sweep's fixed keys, plus the point's
// assignments. Its hash, or (hash empty) the error of an assignment the config rejects, so that
// the point fails without running.
struct PointConfig {
    std::string hash;
    std::string error;
};
PointConfig point_config(const config::Config& base_cfg, const sweep::Point& p) {
    config::Config cfg = base_cfg;
    try {
        for (const auto& [k, v] : p.assignments)
            if (k != sweep::kBaseAxis) cfg.set_assignment(k + "=" + v);
    } catch (const InputError& e) {
        return {"", e.what()};
    }
    return {cfg.hash_hex(), ""};
}

// A stored row is this sweep's result only if its point had the configuration it has now: after
// an edit of the base design, of a file it includes or of the platform, the old rows would be
// silently wrong. Checked before the directory's sweep.json is rewritten.
template <typename BaseConfigOf>
void check_same_configurations(const std::string& dir, const std::vector<Row>& rows, const sweep::PointSpace& points,
                               std::pair<int, int> shard, const BaseConfigOf& base_cfg_of) {
    // A row that is no point of this sweep (edited by hand, or pasted in from another directory)
    // would be judged and ranked with the sweep's own rows.
    std::map<std::size_t, std::pair<std::string, std::string>> stored;   // index -> id, config_hash, in index order
    for (const Row& r : rows) {
        const std::string id = r.value("point_id", std::string());
        const std::string jsonl = (fs::path(dir) / "results.jsonl").string();
        const std::size_t index = r["point_index"].get<std::size_t>();   // read_jsonl checked it
        if (!points.is_point(index, id)) {
            // The same assignments at another index: the axes gained or lost a value since the row ran.
            if (const std::optional<std::size_t> now = points.index_of(id))
                throw InputError(located(jsonl, 0, "holds point_id '" + id + "' as point " + std::to_string(index) +
                                                       ", which is point " + std::to_string(*now) +
                                                       " of this sweep (an axis value was added or removed, or the axes reordered?); use another "
                                                       "--out, or delete the directory to run the sweep again"));
            throw InputError(located(jsonl, 0,
                                     "holds a row (point_id '" + id + "') that is not a point of this sweep; use another "
                                     "--out, or delete the directory to run the sweep again"));
        }
        if (r.contains("config_hash") && r["config_hash"].is_string()) stored[index] = {id, r["config_hash"].get<std::string>()};
    }
    for (const auto& [index, id_hash] : stored) {
        if (!sweep::in_shard(index, shard)) continue;
        const sweep::Point p = points.at(index);
        const std::string now = point_config(base_cfg_of(p), p).hash;
        if (!now.empty() && now != id_hash.second)
            throw InputError(located(dir, 0,
                                     "point " + p.id + " was run with another configuration (config_hash " + id_hash.second +
                                         ", now " + now +
                                         "): the base design, a file it includes, the platform or the sweep file's set: changed; use another "
                                         "--out, or delete the directory to run the sweep again"));
    }
}

// A directory holding rows of another sweep is not resumed: the old rows would be judged, merged
// and ranked as this sweep's. Checked before anything in the directory is touched.
void check_same_sweep(const fs::path& dir, const nlohmann::ordered_json& identity) {
    std::error_code ec;
    if (fs::file_size(dir / "results.jsonl", ec) == 0 || ec) return;   // nothing to resume
    const nlohmann::ordered_json recorded = read_sweep_json(dir);
    const std::string diff = sweep::identity_difference(recorded.is_object() ? recorded.value("identity", nlohmann::ordered_json())
                                                                      : nlohmann::ordered_json(),
                                                 identity);
    if (!diff.empty())
        throw InputError(located((dir / "sweep.json").string(), 0,
                                 "holds rows of another sweep, which differs in its " + diff +
                                     "; use another --out, or delete the directory to run the sweep again"));
}

// A file or directory of DIR that is in the way of what the sweep writes there (`points` as a file,
// `results.csv` as a directory): refused before anything is written, not halfway.
// A merge writes the same files (its `directories` none), so it is checked with `sweep_directories` false.
void check_output_layout(const fs::path& dir, const std::vector<std::string>& axis_keys, bool sweep_directories = true) {
    static const char* const directories[] = {"points", "input", "functional_cache"};
    std::vector<std::string> files = {"results.jsonl", "results.csv", "sweep.json", "report.html", "pareto.svg"};
    for (const std::string& key : axis_keys) files.push_back("axis_" + key + ".svg");   // sweep::write_report's plots
    std::error_code ec;
    if (sweep_directories)
        for (const char* name : directories)
            if (fs::exists(dir / name, ec) && !fs::is_directory(dir / name, ec))
                throw InputError(located((dir / name).string(), 0, "is not a directory, and the sweep keeps its " +
                                                                       std::string(name) + " there; move it away or use another --out"));
    for (const std::string& name : files)
        if (fs::exists(dir / name, ec) && !fs::is_regular_file(dir / name, ec))
            throw InputError(located((dir / name).string(), 0, "is not a regular file, and the sweep writes its " + name +
                                                                   " there; move it away or use another --out"));
}

// The keys of a sweep's axes (sweep::Axis as parsed, sweep::AxisInfo as sweep.json has them).
template <class Axes> std::vector<std::string> axis_keys_of(const Axes& axes) {
    std::vector<std::string> keys;
    for (const auto& a : axes) keys.push_back(a.key);
    return keys;
}

// What a sweep adds to its --out until its first row is recorded is removed again when the sweep
// is refused (or fails) before then, and sweep.json is put back as it was: a refused sweep leaves
// no half-made directory (an empty results.jsonl, a header-only results.csv, input/ without
// sweep.json), and a directory that was there keeps what it had.
class UntilFirstRow {
public:
    explicit UntilFirstRow(const fs::path& dir) : dir_(dir), uncaught_(std::uncaught_exceptions()) {
        std::error_code ec;
        for (auto it = fs::directory_iterator(dir_, ec); !ec && it != fs::directory_iterator(); it.increment(ec))
            before_.insert(it->path().filename().string());
        if (std::ifstream in(dir_ / "sweep.json", std::ios::binary); in) {
            std::ostringstream text;
            text << in.rdbuf();
            sweep_json_ = text.str();
        }
    }
    ~UntilFirstRow() {
        if (kept_ || std::uncaught_exceptions() <= uncaught_) return;
        std::error_code ec;
        std::vector<fs::path> added;
        for (auto it = fs::directory_iterator(dir_, ec); !ec && it != fs::directory_iterator(); it.increment(ec))
            if (!before_.count(it->path().filename().string())) added.push_back(it->path());
        for (const fs::path& p : added) fs::remove_all(p, ec);
        if (sweep_json_) try {
                sweep::write_file_durable((dir_ / "sweep.json").string(), *sweep_json_);
            } catch (const InputError&) {
                // the error being reported already says what is wrong with the directory
            }
    }
    UntilFirstRow(const UntilFirstRow&) = delete;
    UntilFirstRow& operator=(const UntilFirstRow&) = delete;
    void keep() { kept_ = true; }

private:
    fs::path dir_;
    int uncaught_;
    std::set<std::string> before_;
    std::optional<std::string> sweep_json_;
    bool kept_ = false;
};

// The first point of each design the sweep runs, in index order: point 0, or with an axis `base`
// the first point of each of its values.
std::vector<sweep::Point> first_points_of_bases(const sweep::SweepSpec& spec, const sweep::PointSpace& points) {
    std::vector<sweep::Point> firsts;
    if (points.size() == 0) return firsts;
    const auto axis = std::find_if(spec.axes.begin(), spec.axes.end(), [](const sweep::Axis& a) { return a.key == sweep::kBaseAxis; });
    if (axis == spec.axes.end()) return {points.at(0)};
    for (std::size_t v = 0; v < axis->values.size(); ++v)
        firsts.push_back(points.at(points.first_index_with(static_cast<std::size_t>(axis - spec.axes.begin()), v)));
    return firsts;
}

// Whether every value of the axis whose key `shape_error` names is of the wrong shape for the
// base configuration (a section where it has a value, or the reverse): then no point can run.
bool axis_shape_wrong_for_every_value(const sweep::SweepSpec& spec, const config::Config& base, const std::string& shape_error) {
    for (const sweep::Axis& axis : spec.axes) {
        const std::string named = "key '" + axis.key;   // the axis's key, or one inside its section
        const std::size_t at = shape_error.find(named);
        if (axis.key == sweep::kBaseAxis || at == std::string::npos ||
            (shape_error[at + named.size()] != '\'' && shape_error[at + named.size()] != '.'))
            continue;
        for (const std::string& value : axis.values) {
            config::Config cfg = base;
            try {
                cfg.set_assignment(axis.key + "=" + value);
                return false;   // this value fits
            } catch (const config::KeyShapeError&) {
            } catch (const InputError&) {
                return false;   // refused for another reason: a value error of its point
            }
        }
        return true;
    }
    return false;
}

// A misspelt axis or `set` key would fail every point alike, so before any point runs a child
// process (the sweep itself must not elaborate: its children do) builds the first point of each
// base design and stops the sweep on a key the model does not read.
void check_first_points_keys(const sweep::SweepSpec& spec, const std::vector<sweep::Point>& points,
                             const std::function<std::string(const sweep::Point&)>& base_of,
                             const std::function<const config::Config&(const sweep::Point&)>& base_cfg_of,
                             const FrameInput& frame) {
    std::set<std::string> checked;
    for (const sweep::Point& p : points) {
        if (!checked.insert(base_of(p)).second) continue;
        config::Config cfg = base_cfg_of(p);
        try {
            for (const auto& [k, v] : p.assignments)
                if (k != sweep::kBaseAxis) cfg.set_assignment(k + "=" + v);
        } catch (const config::KeyShapeError& e) {
            // A key no value of its axis fits (a section given numbers): the axis is wrong, not a point.
            if (axis_shape_wrong_for_every_value(spec, base_cfg_of(p), e.what()))
                throw InputError(sweep::locate_key_error(spec, e.what()));
            continue;   // a value of the wrong shape fails its own point when it runs
        } catch (const InputError&) {
            continue;   // a value the point fails with when it runs
        }
        if (const std::string error = keys_error_in_child(cfg, frame); !error.empty()) {
            // At the sweep file's line of the key (an axis, a `set` key, or the section holding it).
            if (const std::string at_key = sweep::locate_key_error(spec, error); at_key != error) throw InputError(at_key);
            throw InputError(located(spec.file, spec.axes.front().line, "point " + std::to_string(p.index) + ": " + error));
        }
    }
}

// What is wrong with the embedded scene's frame staged in `input` for the points to read, "" when
// raw.png, calibration.xml and truth.pfm are `image`, `calibration` and `truth`: a damaged,
// edited or half-copied file would fail (or skew) every point.
std::string staged_frame_defect(const fs::path& input, const GreyImage& image, const Calibration& calibration, const DepthMap& truth) {
    const fs::path raw = input / "raw.png", calib = input / "calibration.xml", truth_file = input / "truth.pfm";
    const auto missing = [](const fs::path& f) {
        std::error_code ec;
        return !fs::is_regular_file(f, ec);
    };
    const auto same = [](const auto& a, const auto& b) {   // bit by bit: a float NaN is the same NaN
        return a.width == b.width && a.height == b.height && a.data.size() == b.data.size() &&
               std::memcmp(a.data.data(), b.data.data(), a.data.size() * sizeof a.data[0]) == 0;
    };
    try {
        if (missing(raw)) return raw.string() + ": missing";
        if (!same(read_grey_image(raw.string()), image)) return raw.string() + ": not the embedded scene's raw image";
        if (missing(calib)) return calib.string() + ": missing";
        std::ifstream in(calib, std::ios::binary);
        std::ostringstream text;
        text << in.rdbuf();
        if (text.str() != calibration_to_xml_text(calibration)) return calib.string() + ": not the embedded scene's calibration";
        if (missing(truth_file)) return truth_file.string() + ": missing";
        if (!same(read_pfm(truth_file.string()), truth)) return truth_file.string() + ": not the embedded scene's truth";
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

std::string absolute_cwd(const std::string& p) {
    return p.empty() ? p : fs::absolute(fs::path(p)).lexically_normal().string();
}

std::vector<std::string> columns_of(const sweep::SweepSpec& spec) {
    std::vector<std::string> cols{"point_index", "point_id"};
    auto add = [&](const std::string& c) {
        if (std::find(cols.begin(), cols.end(), c) == cols.end()) cols.push_back(c);
    };
    for (const sweep::Axis& a : spec.axes) add(a.key);
    add("status");
    for (const std::string& m : spec.metrics) add(m);
    add("config_hash");
    add("error");
    return cols;
}

std::vector<sweep::AxisInfo> axes_of(const nlohmann::json& meta) {
    std::vector<sweep::AxisInfo> axes;
    for (const auto& a : meta.at("axes"))
        axes.push_back({a.at("key").get<std::string>(), a.at("values").get<std::vector<std::string>>()});
    return axes;
}

struct SweepOptions {
    std::string sweep_file;
    std::string out_dir;
    int jobs = 0;
    double timeout_s = 600;
    std::string shard;
    std::string image, calib, truth, bayer;
    int sample_bits = 0;
    bool dry_run = false;
    bool prune_points = false;
};

// A point ready to run: its row so far and the child's arguments.
struct Pending {
    sweep::Point point;
    Row row;
    std::vector<std::string> args;
    std::string dir;
    std::string early_error;  // the config rejected the assignments before any run
};

struct Running {
    Pending p;
    sweep::Child child;
};

// The sweep's frame. A file the sweep file names that is missing or bad is refused at the line
// naming it ("sweep.yaml:4: input.image: raw.png: cannot decode image"); files from the command
// line are refused as `run` refuses them. `from_sweep_file`: input key -> the path it gave.
FrameInput load_sweep_frame(const sweep::SweepSpec& spec, const FrameInputOptions& options,
                            const std::vector<std::pair<std::string, std::string>>& from_sweep_file) {
    try {
        return load_frame_input(options);
    } catch (const InputError& e) {
        const std::string message = e.what();
        for (const auto& [key, path] : from_sweep_file) {
            const auto line = spec.input_lines.find(key);
            // "path: ..." exactly: an image frame.png is not the calibration frame.png.xml
            if (path.empty() || line == spec.input_lines.end() || message.rfind(path + ": ", 0) != 0) continue;
            throw InputError(located(spec.file, line->second, std::string("input.").append(key).append(": ").append(message)));
        }
        throw;
    }
}

int run_sweep(const SweepOptions& o, CLI::App* cmd) {
    const sweep::SweepSpec spec = sweep::parse_sweep_file(o.sweep_file);
    const fs::path sweep_dir = fs::absolute(fs::path(o.sweep_file)).parent_path();
    // A frame given on the command line replaces the sweep file's whole input: the file's
    // calibration, truth, Bayer pattern and sample bits describe the file's own image.
    if (!o.image.empty() && o.calib.empty())
        throw InputError(located(o.image, 0, "--image needs --calib (the RayCalibData XML of this image; the sweep file's input "
                                             "belongs to its own image)"));
    if (o.image.empty() && !o.calib.empty())
        throw InputError(located(o.calib, 0, "--calib needs --image (the raw image it calibrates)"));
    const bool frame_from_command_line = !o.image.empty();
    std::string image = frame_from_command_line ? absolute_cwd(o.image) : absolute_from(sweep_dir, spec.image);
    std::string calib = frame_from_command_line ? absolute_cwd(o.calib) : absolute_from(sweep_dir, spec.calib);
    std::string truth = !o.truth.empty() ? absolute_cwd(o.truth) : frame_from_command_line ? "" : absolute_from(sweep_dir, spec.truth);
    const std::string file_bayer = frame_from_command_line || spec.bayer.empty() ? "none" : spec.bayer;
    const std::string bayer = to_string(bayer_pattern_from(o.bayer.empty() ? file_bayer : o.bayer));
    if (bayer != "none" && image.empty()) throw InputError("--bayer " + bayer + " needs an image (input.image or --image)");
    const double timeout_s = cmd->count("--timeout-s") ? o.timeout_s : spec.timeout_s.value_or(o.timeout_s);
    if (!(timeout_s > 0)) throw InputError("--timeout-s: expected a number > 0");
    const std::pair<int, int> shard = cmd->count("--shard") ? sweep::parse_shard_of_points(o.shard) : std::pair{0, 1};
    const int jobs = o.jobs > 0 ? o.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));

    // Computed from their index, never listed whole: a shard of a large sweep costs its own points.
    const sweep::PointSpace points(spec);
    const std::vector<sweep::Point> first_points = first_points_of_bases(spec, points);
    // Every base design must load (the sweep's `base`, or each value of the axis `base`, loaded
    // once per file); each point's assignments are applied as it is queued, so a value that the
    // config rejects fails that point at once and every row gets its config_hash.
    auto base_of = [&](const sweep::Point& p) { return absolute_from(sweep_dir, sweep::point_base(spec, p)); };
    std::map<std::string, config::Config> base_cfgs;
    for (const sweep::Point& p : first_points) {
        const std::string base = base_of(p);
        if (base_cfgs.count(base)) continue;
        std::optional<config::Config> cfg;
        std::error_code ec;
        if (!spec.base.empty() && !fs::exists(base, ec))   // say which line of the sweep names it
            throw InputError(located(spec.file, spec.base_line, "key 'base': design file '" + base + "' does not exist"));
        if (!spec.base.empty() && fs::is_directory(base, ec))
            throw InputError(located(spec.file, spec.base_line, "key 'base': '" + base + "' is a directory, not a design file"));
        try {
            cfg = config::Config::load(base);
        } catch (const InputError& e) {
            if (!spec.base.empty()) throw;
            // A design named by the axis: say where the sweep file names it.
            const auto axis = std::find_if(spec.axes.begin(), spec.axes.end(),
                                           [](const sweep::Axis& a) { return a.key == sweep::kBaseAxis; });
            throw InputError(located(spec.file, axis->line, std::string("axis 'base': ") + e.what()));
        }
        try {
            for (const auto& [k, v] : spec.fixed) cfg->set_assignment(k + "=" + v);
        } catch (const InputError& e) {
            throw InputError(sweep::locate_key_error(spec, e.what()));   // at the `set:` key's line
        }
        base_cfgs.emplace(base, std::move(*cfg));
    }
    auto base_cfg_of = [&](const sweep::Point& p) -> const config::Config& { return base_cfgs.at(base_of(p)); };
    const std::vector<std::string> columns = columns_of(spec);
    // The frame every point runs on: a missing or bad file stops the sweep here, not in every point.
    const int sample_bits = o.sample_bits ? o.sample_bits : frame_from_command_line ? 0 : spec.sample_bits;
    const FrameInputOptions frame_options{image, calib, truth, "", bayer, sample_bits,
                                          {"input.image or --image", "input.calib or --calib", "input.sample_bits or --sample-bits"}};
    std::vector<std::pair<std::string, std::string>> from_sweep_file;
    if (!frame_from_command_line) from_sweep_file = {{"image", image}, {"calib", calib}};
    if (o.truth.empty() && !frame_from_command_line) from_sweep_file.emplace_back("truth", truth);
    const FrameInput frame = load_sweep_frame(spec, frame_options, from_sweep_file);
    std::vector<std::string> base_hashes;
    for (const auto& [path, cfg] : base_cfgs) base_hashes.push_back(cfg.hash_hex());
    const nlohmann::ordered_json identity =
        sweep::sweep_identity(spec, base_hashes, sweep::input_identity(image, calib, truth, bayer, sample_bits, kDefaultSceneName));

    // Keys no design reads stop the sweep (and a dry run) before any point runs.
    check_first_points_keys(spec, first_points, base_of, base_cfg_of, frame);
    if (o.dry_run) {
        print_input_warnings(frame);
        for (std::size_t i = static_cast<std::size_t>(shard.first); i < points.size(); i += static_cast<std::size_t>(shard.second)) {
            const sweep::Point p = points.at(i);
            std::string line = std::to_string(p.index) + " " + p.id;
            for (const auto& [k, v] : p.assignments) line += " " + k + "=" + v;
            // A point the run would refuse before simulating fails; say so now: a value the design
            // refuses, and (elaborated on the sweep's frame in a child, as the run does) a buffer
            // too small for the camera or a design too large for the device.
            config::Config cfg = base_cfg_of(p);
            std::string error;
            try {
                for (const auto& [k, v] : p.assignments)
                    if (k != sweep::kBaseAxis) cfg.set_assignment(k + "=" + v);
                error = keys_error_in_child(cfg, frame, system::build_errors::report);   // the design read there too
            } catch (const InputError& e) {
                error = e.what();
            }
            if (!error.empty()) line += "  # fails: " + sweep::locate_key_error(spec, error);
            std::printf("%s\n", line.c_str());
        }
        return 0;
    }

    // One writer per directory: the rows another sweep is still appending are neither judged
    // for resume nor interleaved with this one's.
    std::optional<sweep::DirectoryLock> lock = sweep::lock_if_directory(o.out_dir);
    auto check_resumable = [&] {
        check_same_build(fs::path(o.out_dir));
        check_same_configurations(o.out_dir, sweep::read_jsonl((fs::path(o.out_dir) / "results.jsonl").string()), points,
                                  shard, base_cfg_of);
        check_same_sweep(fs::path(o.out_dir), identity);
        check_output_layout(fs::path(o.out_dir), axis_keys_of(spec.axes));
    };
    check_resumable();
    const OutputDir output_dir(o.out_dir);
    if (!lock) {
        lock.emplace(o.out_dir);   // new directory: another sweep may have made it meanwhile
        check_resumable();
    }
    const int lock_fd = lock->fd();
    const fs::path out(o.out_dir);
    UntilFirstRow until_first_row(out);   // destroyed before output_dir, which removes the empty directory it made
    // Refuses rows the CSV holds that the JSONL lost before anything else is written here.
    sweep::ResultsStore store(o.out_dir, columns);
    for (const std::string& n : store.notes()) std::fprintf(stderr, "sweep: %s\n", n.c_str());
    // Past every refusal of the directory: once here; each point's run says it again in its stderr.txt.
    print_input_warnings(frame);
    if (image.empty()) {
        // The embedded scene is rendered once for the whole sweep, not once per point, and staged
        // again when what a run left there is not its frame.
        const fs::path input = fs::absolute(out / "input");
        std::optional<RenderedScene> rendered;   // the frame's truth is --truth's when one is given
        if (!truth.empty()) rendered = render_scene(builtin_scene(kDefaultSceneName));
        const std::string defect =
            staged_frame_defect(input, frame.image, frame.calibration, rendered ? rendered->truth : *frame.truth);
        if (!defect.empty()) {
            std::error_code ec;
            if (fs::exists(input, ec)) std::fprintf(stderr, "sweep: %s; staged the embedded scene again\n", defect.c_str());
            if (!rendered) rendered = render_scene(builtin_scene(kDefaultSceneName));
            write_rendered_scene(*rendered, input.string());
        }
        image = (input / "raw.png").string();
        calib = (input / "calibration.xml").string();
        if (truth.empty()) truth = (input / "truth.pfm").string();   // a --truth given stays the points' truth
    }
    // Points that differ only in timing parameters share the frame's functional results.
    const std::string functional_cache = fs::absolute(out / "functional_cache").string();
    prepare_functional_cache_dir(functional_cache);   // before the points start, not by each of them
    nlohmann::ordered_json meta;
    meta["name"] = spec.name;
    meta["sweep_file"] = fs::absolute(fs::path(o.sweep_file)).lexically_normal().string();
    if (!spec.base.empty()) meta["base"] = absolute_from(sweep_dir, spec.base);
    meta["mode"] = spec.mode == sweep::CombineMode::zip ? "zip" : "cartesian";
    meta["total_points"] = points.size();
    meta["plensim_sources"] = build::kModelSources;   // the code the rows were computed with
    meta["columns"] = columns;
    meta["axes"] = nlohmann::ordered_json::array();
    for (const sweep::Axis& a : spec.axes) meta["axes"].push_back({{"key", a.key}, {"values", a.values}});
    meta["constraints"] = nlohmann::ordered_json::array();
    for (const sweep::Constraint& c : spec.constraints) meta["constraints"].push_back(c.text);
    meta["identity"] = identity;

    sweep::write_file_durable((out / "sweep.json").string(), json_text(meta, 2) + "\n");

    const std::size_t in_shard = sweep::points_in_shard(points.size(), shard);
    std::set<std::string> done_ids;   // the rows are points of this sweep (check_same_configurations)
    for (const Row& r : store.rows())
        if (sweep::in_shard(r["point_index"].get<std::size_t>(), shard)) done_ids.insert(r["point_id"].get<std::string>());
    const std::size_t done_in_shard = done_ids.size();
    // The shard's points are queued as the jobs take them, not listed beforehand.
    auto pending_of = [&](const sweep::Point& p) {
        Pending pend;
        pend.point = p;
        pend.row["point_index"] = p.index;
        pend.row["point_id"] = p.id;
        for (const auto& [k, v] : p.assignments) pend.row[k] = v;
        pend.dir = (out / "points" / p.id).string();
        const PointConfig pc = point_config(base_cfg_of(p), p);
        if (pc.error.empty()) pend.row["config_hash"] = pc.hash;
        else pend.early_error = sweep::locate_key_error(spec, pc.error);
        pend.args = {"run", base_of(p), "--out", pend.dir, "--functional-cache", functional_cache, "--report-only"};
        if (!image.empty()) pend.args.insert(pend.args.end(), {"--image", image});
        if (!calib.empty()) pend.args.insert(pend.args.end(), {"--calib", calib});
        if (!truth.empty()) pend.args.insert(pend.args.end(), {"--truth", truth});
        if (bayer != "none") pend.args.insert(pend.args.end(), {"--bayer", bayer});
        if (sample_bits) pend.args.insert(pend.args.end(), {"--sample-bits", std::to_string(sample_bits)});
        for (const auto& [k, v] : spec.fixed) pend.args.insert(pend.args.end(), {"--set", k + "=" + v});
        for (const auto& [k, v] : p.assignments)
            if (k != sweep::kBaseAxis) pend.args.insert(pend.args.end(), {"--set", k + "=" + v});
        return pend;
    };
    std::size_t next_index = static_cast<std::size_t>(shard.first);
    auto next_pending = [&]() -> std::optional<Pending> {
        while (next_index < points.size()) {
            const sweep::Point p = points.at(next_index);
            next_index += static_cast<std::size_t>(shard.second);
            if (!store.done(p.id)) return pending_of(p);
        }
        return std::nullopt;
    };
    if (done_in_shard)
        std::fprintf(stderr, "sweep: resuming, %zu of %zu points already done\n", done_in_shard, in_shard);
    if (in_shard == 0)   // more shards than points: a cluster job with nothing to do, not an error
        std::fprintf(stderr, "sweep: shard %d/%d holds no point (the sweep has %zu)\n", shard.first, shard.second, points.size());

    sweep::Progress progress(in_shard, done_in_shard, ::isatty(2) != 0);
    const std::string exe = sweep::self_exe();
    std::vector<std::unique_ptr<Running>> running;
    const sweep::AskAllToEndOnExit ask_all_to_end{running, [](const std::unique_ptr<Running>& r) { return &r->child; }};

    auto record = [&](Pending& p, const std::string& status, const std::string& error, double wall_s) {
        Row& row = p.row;
        row["status"] = status;
        if (!error.empty()) row["error"] = error;
        row["wall_s"] = std::round(wall_s * 1000) / 1000;
        // Columns in header order first, extra fields (wall_s) after.
        Row ordered;
        for (const std::string& c : columns)
            if (row.contains(c)) ordered[c] = row[c];
        for (auto it = row.begin(); it != row.end(); ++it)
            if (!ordered.contains(it.key())) ordered[it.key()] = it.value();
        store.append(ordered);
        until_first_row.keep();   // a row is a result: the directory is the sweep's from now on
        progress.point_done(p.point.id + " " + status + (error.empty() ? "" : ": " + error));
    };

    bool first_report_checked = false;
    std::vector<std::string> noted_early;   // metrics the first report lacked, named then with keys like them
    auto finish = [&](Running& r) {
        Pending& p = r.p;
        const double wall = r.child.elapsed_s();
        const std::string err_path = (fs::path(p.dir) / "stderr.txt").string();
        if (r.child.status() != 0) {
            const std::string last = sweep::locate_key_error(spec, sweep::last_line(err_path));
            const std::string prefix = r.child.signalled() ? "killed by signal " + std::to_string(r.child.status() - 128)
                                                           : "exit status " + std::to_string(r.child.status());
            record(p, "failed", prefix + (last.empty() ? "" : ": " + last), wall);
            return;
        }
        nlohmann::json report = nlohmann::json::parse(std::ifstream((fs::path(p.dir) / "report.json").string()),
                                                      nullptr, false);
        if (report.is_discarded() || !report.is_object()) {
            record(p, "failed", "exit status 0 but no readable report.json", wall);
            return;
        }
        // A metric or constraint the first report lacks is most likely misspelt: said now, with the
        // report's keys like it, not after the last point (other designs' reports may still have it).
        if (!first_report_checked) {
            first_report_checked = true;
            auto missing = [&](const std::string& what, const std::string& metric) {
                if (sweep::find_metric(report, metric)) return;
                noted_early.push_back(metric);
                std::string like;
                for (const std::string& k : sweep::metrics_like(report, metric)) like += (like.empty() ? "" : ", ") + k;
                progress.note("sweep: " + what + "metric '" + metric + "' is not in point " + std::to_string(p.point.index) +
                              "'s report.json (" + (like.empty() ? "misspelt?" : "its keys like it: " + like) + ")");
            };
            std::vector<std::string> constrained;
            for (const sweep::Constraint& c : spec.constraints) {
                missing("constraint '" + c.text + "': ", c.metric);
                constrained.push_back(c.metric);
            }
            for (const std::string& m : spec.metrics)
                if (std::find(constrained.begin(), constrained.end(), m) == constrained.end()) missing("", m);
        }
        for (const std::string& m : spec.metrics)
            if (const nlohmann::json* v = sweep::find_metric(report, m)) p.row[m] = *v;
        if (const nlohmann::json* h = sweep::find_metric(report, "design.config_hash"); h && h->is_string())
            p.row["config_hash"] = *h;
        std::string violated = sweep::violated_constraint(spec.constraints, report);
        // A run that broke the AXI protocol has timing not to be trusted: it must not win the sweep.
        if (const nlohmann::json* v = sweep::find_metric(report, "transactions.protocol_violations");
            violated.empty() && v && v->is_number_unsigned() && v->get<std::uint64_t>() > 0)
            violated = std::to_string(v->get<std::uint64_t>()) + " AXI protocol violations (transactions.protocol_violations): its timing is not to be trusted";
        record(p, violated.empty() ? "ok" : "rejected", violated, wall);
        if (o.prune_points) {
            std::error_code ec;
            fs::remove_all(p.dir, ec);
        }
    };

    std::optional<Pending> queued = next_pending();
    while (queued || !running.empty()) {
        while (queued && static_cast<int>(running.size()) < jobs) {
            Pending p = std::move(*queued);
            queued = next_pending();
            if (!p.early_error.empty()) {
                record(p, "failed", p.early_error, 0.0);
                continue;
            }
            std::error_code ec;
            fs::create_directories(p.dir, ec);
            if (ec) throw InputError(located(p.dir, 0, "cannot create the point's directory: " + ec.message()));
            fs::remove(fs::path(p.dir) / "report.json", ec);
            // A forked copy of this process runs the point (SystemC elaborates once per process);
            // no exec, so the libraries are not linked again for every point.
            const std::vector<std::string> args = p.args;
            auto point_job = [args, lock_fd] {
                ::close(lock_fd);   // the lock is the sweep's (apps/sweep/dir_lock.h)
                return run_cli(args);
            };
            sweep::Child child(point_job, (fs::path(p.dir) / "stdout.txt").string(),
                               (fs::path(p.dir) / "stderr.txt").string());
            running.push_back(std::make_unique<Running>(Running{std::move(p), std::move(child)}));
        }
        bool any = false;
        for (std::size_t i = 0; i < running.size();) {
            Running& r = *running[i];
            if (r.child.poll()) {
                finish(r);
            } else if (r.child.elapsed_s() > timeout_s) {
                const pid_t pid = r.child.pid();
                r.child.kill();
                sweep::remove_partial_outputs(pid, {r.p.dir, functional_cache});
                char msg[96];
                std::snprintf(msg, sizeof msg, "timed out after %g s (killed)", timeout_s);
                record(r.p, "timeout", msg, r.child.elapsed_s());
            } else {
                ++i;
                continue;
            }
            running.erase(running.begin() + static_cast<std::ptrdiff_t>(i));
            any = true;
        }
        progress.tick();
        if (!any) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    progress.finish();

    store.finalize();
    // A metric no report has is most likely misspelt: its column would stay empty without a word.
    // `numbers`: only a number (or a boolean) counts, as a constraint needs one.
    auto in_no_report = [&](const std::string& m, bool numbers) {
        bool ran = false, found = false;
        for (const Row& r : store.rows()) {
            const std::string st = r.value("status", std::string());
            if (st != "ok" && st != "rejected") continue;
            ran = true;
            found = found || (r.contains(m) && !r[m].is_null() && (!numbers || r[m].is_number() || r[m].is_boolean()));
        }
        return ran && !found;
    };
    std::vector<std::string> unjudged;   // constraints no point's report could be judged by
    for (const sweep::Constraint& c : spec.constraints) {
        if (!in_no_report(c.metric, true)) continue;
        const bool present = !in_no_report(c.metric, false);   // a section or a text there
        unjudged.push_back(located(spec.file, c.line, "constraint '" + c.text + "': metric '" + c.metric + "' is " +
                                                          (present ? "no number" : "in no point's report.json") +
                                                          (present ? " in any point's report.json (a section or a text)" : "") +
                                                          ", so it rejected every point that ran" + (present ? "" : " (misspelt?)")));
    }
    for (const std::string& m : spec.metrics) {
        if (!in_no_report(m, false)) continue;
        if (std::any_of(spec.constraints.begin(), spec.constraints.end(), [&](const sweep::Constraint& c) { return c.metric == m; })) continue;
        const bool noted = std::find(noted_early.begin(), noted_early.end(), m) != noted_early.end();
        std::fprintf(stderr, "sweep: metric '%s' is in no point's report.json (%s)\n", m.c_str(),
                     noted ? "its column is empty; the keys like it were named above" : "misspelt?");
    }
    const std::vector<sweep::AxisInfo> axes = axes_of(meta);
    sweep::write_report(o.out_dir, "Sweep " + spec.name, columns, axes, store.rows());
    std::map<std::string, int> by_status;
    std::size_t ran_in_shard = 0;
    for (const Row& r : store.rows()) {
        const std::string st = r.value("status", std::string());
        ++by_status[st];
        if ((st == "ok" || st == "rejected") && sweep::in_shard(r.value("point_index", std::size_t{0}), shard)) ++ran_in_shard;
    }
    std::string summary;
    for (const auto& [s, n] : by_status) summary += (summary.empty() ? " (" : ", ") + std::to_string(n) + " " + s;
    if (!summary.empty()) summary += ")";
    std::printf("sweep '%s': %zu rows%s; wrote %s/results.csv, results.jsonl, report.html\n", spec.name.c_str(),
                store.rows().size(), summary.c_str(), o.out_dir.c_str());
    if (in_shard > 0) std::printf("sweep '%s': %s\n", spec.name.c_str(), sweep::fastest_summary(axes, store.rows()).c_str());
    // Failed points are rows and the sweep goes on; but when not one point ran, the sweep is what
    // is wrong (a design that fits no point, a frame no point can take), and a script must see it.
    if (in_shard > 0 && ran_in_shard == 0) {
        std::fprintf(stderr, "sweep: no point ran (%zu failed or timed out; results.csv's error column says why)\n", in_shard);
        return 1;
    }
    // Every point rejected by a constraint that cannot hold: the sweep is what is wrong, as above.
    if (!unjudged.empty()) {
        for (const std::string& e : unjudged) std::fprintf(stderr, "plensim: error: %s\n", e.c_str());
        return 1;
    }
    return 0;
}

int run_merge(const std::vector<std::string>& given_dirs, const std::string& out_dir) {
    // --out, when it is also named as an input, is read first as when it is not named: its rows
    // win a tie between duplicates (docs/sweeps.md, "Merge").
    std::vector<std::string> dirs = given_dirs;
    {
        std::error_code ec;
        const auto out_named = std::find_if(dirs.begin(), dirs.end(), [&](const std::string& d) { return fs::equivalent(d, out_dir, ec); });
        if (out_named != dirs.end()) std::rotate(dirs.begin(), out_named, out_named + 1);
    }
    nlohmann::ordered_json meta;
    std::vector<Row> rows;
    std::vector<std::string> notes;
    auto read_rows = [&](const std::string& d) {
        const std::string jsonl = (fs::path(d) / "results.jsonl").string();
        std::size_t torn = 0;
        // judged against its results.csv, as a resumed sweep judges its own directory
        std::vector<Row> read = sweep::read_rows_judged(d, &torn);
        for (Row& r : read) rows.push_back(std::move(r));
        if (torn) notes.push_back(jsonl + ": ignored a torn last line (" + std::to_string(torn) + " bytes)");
    };
    for (const std::string& d : dirs) {
        const std::string mp = (fs::path(d) / "sweep.json").string();
        std::ifstream in(mp, std::ios::binary);
        if (!in) throw InputError(located(mp, 0, "cannot read (not a sweep output directory?)"));
        nlohmann::ordered_json m = nlohmann::ordered_json::parse(in, nullptr, false);
        if (m.is_discarded() || !m.is_object() || !m.contains("columns") || !m.contains("axes"))
            throw InputError(located(mp, 0, "not a sweep description (columns, axes)"));
        if (meta.is_null()) meta = m;
        else if (m["columns"] != meta["columns"] || m["axes"] != meta["axes"])
            throw InputError(located(mp, 0, "a different sweep than " + dirs.front() + " (columns or axes differ)"));
        else if (recorded_sources(m) != recorded_sources(meta))
            throw InputError(located(mp, 0, "results of another plensim build than " + dirs.front() + " (sources " +
                                                recorded_sources(m) + " against " + recorded_sources(meta) + ")"));
        else if (const std::string diff = sweep::identity_difference(m.value("identity", nlohmann::ordered_json()),
                                                              meta.value("identity", nlohmann::ordered_json()));
                 !diff.empty())
            throw InputError(located(mp, 0, "a different sweep than " + dirs.front() + ": it differs in its " + diff));
        read_rows(d);
    }
    // The output may be a directory of this sweep (merged before, or one of the shards), not
    // another's; its rows are one of the inputs, so merging into it adds to them and loses none.
    std::optional<sweep::DirectoryLock> lock = sweep::lock_if_directory(out_dir);   // not while a sweep writes it
    const fs::path out_meta = fs::path(out_dir) / "sweep.json";
    const std::size_t input_rows = rows.size();
    std::size_t out_rows = 0;
    std::error_code ec;
    if (fs::exists(out_meta, ec)) {
        const nlohmann::ordered_json existing = read_sweep_json(fs::path(out_dir));
        if (!existing.is_object() || existing.value("columns", nlohmann::ordered_json()) != meta["columns"] ||
            existing.value("axes", nlohmann::ordered_json()) != meta["axes"] ||
            !sweep::identity_difference(existing.value("identity", nlohmann::ordered_json()), meta.value("identity", nlohmann::ordered_json())).empty())
            throw InputError(located(out_meta.string(), 0, "--out holds another sweep's results; merge into a new directory"));
        if (recorded_sources(existing) != recorded_sources(meta))
            throw InputError(located(out_meta.string(), 0, "--out holds results of another plensim build (sources " +
                                                               recorded_sources(existing) + " against " + recorded_sources(meta) +
                                                               "); merge into a new directory"));
        const bool named = std::any_of(dirs.begin(), dirs.end(), [&](const std::string& d) { return fs::equivalent(d, out_dir, ec); });
        if (!named) {
            // First, so that of two rows alike the one --out holds is the one kept.
            std::vector<Row> inputs = std::move(rows);
            rows.clear();
            read_rows(out_dir);
            out_rows = rows.size();
            for (Row& r : inputs) rows.push_back(std::move(r));
        }
    } else if (fs::file_size(fs::path(out_dir) / "results.jsonl", ec) > 0 && !ec) {
        throw InputError(located((fs::path(out_dir) / "results.jsonl").string(), 0,
                                 "--out holds rows without a sweep.json to say which sweep they belong to; merge into a new directory"));
    }
    // Only rows of this sweep's points: the ids follow from the axes (sweep::PointSpace).
    sweep::SweepSpec spec;
    spec.file = (fs::path(dirs.front()) / "sweep.json").string();
    spec.mode = meta.value("mode", std::string()) == "zip" ? sweep::CombineMode::zip : sweep::CombineMode::cartesian;
    const std::vector<sweep::AxisInfo> axes = axes_of(nlohmann::json::parse(json_text(meta)));
    for (const sweep::AxisInfo& a : axes) spec.axes.push_back({a.key, a.values, 0});
    const sweep::PointSpace points(spec);
    const std::size_t read = rows.size();
    std::erase_if(rows, [&](const Row& r) {
        return !points.is_point(r["point_index"].get<std::size_t>(), r["point_id"].get<std::string>());
    });
    if (rows.size() != read)
        notes.push_back(std::to_string(read - rows.size()) + " rows dropped: their point_id and point_index are not a point of the sweep");
    const std::size_t before = rows.size();
    std::size_t differing = 0;
    rows = sweep::dedupe_sorted(std::move(rows), &differing);
    if (differing)
        notes.push_back(std::to_string(differing) +
                        " duplicate rows differ in status; a row that ran (ok or rejected) was kept over a failed or timed-out one");
    for (const std::string& n : notes) std::fprintf(stderr, "merge: %s\n", n.c_str());
    check_output_layout(fs::path(out_dir), axis_keys_of(axes), /*sweep_directories=*/false);   // before anything is written
    const OutputDir output_dir(out_dir);
    if (!lock) lock.emplace(out_dir);
    const fs::path out(out_dir);
    const std::vector<std::string> columns = meta["columns"].get<std::vector<std::string>>();
    // All of the merge's files or none (a full disk, a signal): --out keeps its earlier set whole.
    std::vector<std::pair<std::string, std::string>> files{{(out / "sweep.json").string(), json_text(meta, 2) + "\n"},
                                                           {(out / "results.jsonl").string(), sweep::jsonl_text(rows)},
                                                           {(out / "results.csv").string(), sweep::csv_text(columns, rows)}};
    for (auto& f : sweep::report_files(out_dir, "Sweep " + meta.value("name", std::string("sweep")), columns, axes, rows))
        files.push_back(std::move(f));
    std::vector<std::string> targets;
    for (const auto& f : files) targets.push_back(f.first);
    const StagedOutputs staged(targets);
    OutputFileSet output;
    output.make_durable();   // as the sweep writes its own results (sweep::write_file_durable)
    for (const auto& [path, text] : files) output.add_text(path, text);
    output.commit();
    const std::size_t total = meta.value("total_points", std::size_t{0});
    // e.g. "merge: 2 rows (1 from 1 directory, 2 that --out held; 1 duplicate dropped)"
    std::printf("merge: %zu rows (%zu from %zu director%s", rows.size(), input_rows, dirs.size(), dirs.size() == 1 ? "y" : "ies");
    if (out_rows) std::printf(", %zu that --out held", out_rows);
    std::printf("; %zu duplicate%s dropped)", before - rows.size(), before - rows.size() == 1 ? "" : "s");
    if (total > rows.size()) std::printf(", %zu of %zu points missing", total - rows.size(), total);
    std::printf("; wrote %s\n", out_dir.c_str());
    std::printf("merge: %s\n", sweep::fastest_summary(axes, rows).c_str());
    return 0;
}

}  // namespace

void register_sweep_command(CLI::App& app, int& status) {
    auto o = std::make_shared<SweepOptions>();
    CLI::App* cmd = app.add_subcommand("sweep", "run a design-space sweep (docs/sweeps.md); rerun to resume");
    cmd->add_option("sweep", o->sweep_file, "sweep file (YAML)")->required();
    cmd->add_option("--out", o->out_dir, "output directory (results.csv, results.jsonl, report.html, points/)");
    cmd->add_option("-j,--jobs", o->jobs, "points run at a time (default, or 0: the number of CPUs)")
        ->check(integer_in(0, 4096));
    cmd->add_option("--timeout-s", o->timeout_s, "kill a point after this many seconds (default 600, or timeout_s)");
    cmd->add_option("--shard", o->shard, "run only points with index % N == K, as K/N (docs/cluster.md)");
    cmd->add_option("--image", o->image, "raw image for every point, with --calib (replaces the sweep file's whole input section)");
    cmd->add_option("--calib", o->calib, "calibration XML of --image");
    cmd->add_option("--truth", o->truth, "ground-truth PFM for every point (overrides input.truth)");
    cmd->add_option("--bayer", o->bayer, "Bayer pattern of the image for every point (overrides input.bayer; plensim run --bayer)");
    cmd->add_option("--sample-bits", o->sample_bits,
                    "significant bits of a 16-bit image for every point (overrides input.sample_bits; plensim run --sample-bits)")
        ->check(integer_in(9, 16));
    cmd->add_flag("--prune-points", o->prune_points,
                  "delete DIR/points/<id> of points that ran (ok or rejected) once their row is written");
    cmd->add_flag("--dry-run", o->dry_run, "list the points (index, point_id, assignments; '# fails: ...' after one whose design is refused) and exit");
    // A point's overrides belong to the sweep file, where resume and merge see them; a --set here
    // would change every point behind their ids.
    auto refused_set = std::make_shared<std::vector<std::string>>();
    cmd->add_option("--set", *refused_set, "not taken: put an override under `set:` in the sweep file (every point) or make it an axis")
        ->allow_extra_args(false);   // one word: the sweep file after it stays the sweep file
    cmd->callback([o, cmd, refused_set, &status] {
        if (!refused_set->empty())
            throw InputError("sweep: --set " + refused_set->front() +
                             ": a sweep takes its overrides from the sweep file: put it under `set:` (every point) or make it an axis");
        if (!o->dry_run && o->out_dir.empty()) throw CLI::RequiredError("--out");
        status = run_sweep(*o, cmd);
    });
}

void register_merge_command(CLI::App& app, int& status) {
    auto dirs = std::make_shared<std::vector<std::string>>();
    auto out = std::make_shared<std::string>();
    CLI::App* cmd = app.add_subcommand("merge", "join the output directories of sweep shards (dedupe by point_id)");
    cmd->add_option("dirs", *dirs, "sweep output directories")->required();
    cmd->add_option("--out", *out, "merged output directory")->required();
    cmd->callback([dirs, out, &status] { status = run_merge(*dirs, *out); });
}

}  // namespace plensim::app
