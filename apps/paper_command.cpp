// plensim paper: every Table 3 design of configs/paper/ on the embedded scene, side by side with
// the paper's figures (Table 3, Table 5). Each row runs `plensim run` in its own process.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "apps/cli_checks.h"
#include "apps/commands.h"
#include "apps/config_dir.h"
#include "apps/frame_input.h"
#include "kernels/yaml_file.h"
#include "model/config/config.h"
#include "model/system/plen_system.h"
#include "apps/sweep/dir_lock.h"
#include "apps/sweep/paper_row.h"
#include "apps/sweep/runner.h"
#include "kernels/errors.h"
#include "kernels/image_io.h"

namespace plensim::app {
namespace {

nlohmann::json read_json(const std::string& path) {
    std::ifstream in(path);
    if (!in) return nullptr;
    try {
        return nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception&) {
        return nullptr;
    }
}

// A row's speed against the row before it: times within 0.01 % of each other count as the same.
const char* speed_against(double ms, double previous_ms) {
    if (std::abs(ms - previous_ms) <= 1e-4 * previous_ms) return "the same";
    return ms < previous_ms ? "faster" : "slower";
}

// The order of speed, step by step (Table 3 lists the rows in the order the design was optimised):
// each row against the row before it, in the paper and in the model. Appends the report's line.
nlohmann::json order_of_speed(const nlohmann::json& rows, std::string& text) {
    nlohmann::json steps = nlohmann::json::array();
    std::vector<std::string> differences;
    std::size_t agree = 0;
    for (std::size_t i = 1; i < rows.size(); ++i) {
        const nlohmann::json &row = rows[i], &before = rows[i - 1];
        if (!row.contains("model_ms") || !before.contains("model_ms")) continue;
        const char* paper = speed_against(row["paper_ms"].get<double>(), before["paper_ms"].get<double>());
        const char* model = speed_against(row["model_ms"].get<double>(), before["model_ms"].get<double>());
        const bool same = std::string(paper) == model;
        steps.push_back({{"row", row["name"]}, {"previous", before["name"]}, {"paper", paper}, {"model", model}, {"agrees", same}});
        if (same) ++agree;
        else
            differences.push_back(row["name"].get<std::string>() + " against " + before["name"].get<std::string>() + ": paper " + paper +
                                  ", model " + model);
    }
    if (!steps.empty())
        text += "\nOrder of speed, each row against the one before: as in the paper in " + std::to_string(agree) + " of " +
                std::to_string(steps.size()) + " steps" + (differences.empty() ? std::string() : " (not: " + joined(differences, "; ") + ")") + "\n";
    return steps;
}

// Where a table's rows run before they replace the earlier table's (inside --out, under its lock):
// the runs in one directory, the earlier table's row directories moved aside in another.
constexpr const char* kStagingDirName = ".paper-staging";
constexpr const char* kStagedRunsDir = "runs";
constexpr const char* kEarlierDir = "earlier";
// A run of a failed row is kept beside the earlier table's row, as DIR/<row>.failed.
constexpr const char* kFailedSuffix = ".failed";
// The table's own files in --out, beside the rows' directories.
constexpr const char* kTableFiles[] = {"paper.json", "paper.txt"};

std::string row_directory_name(const std::string& file) { return std::filesystem::path(file).stem().string(); }
std::string worst_case_directory_name(const std::string& row_directory) { return row_directory + "_worst_case"; }

// Which file a row's `file:` names, whatever its spelling (08_memory_opt.yaml, ./08_memory_opt.yaml,
// an absolute path): two spellings of one design are one row.
std::string row_file_identity(const std::filesystem::path& paper_dir, const std::string& file) {
    std::error_code ec;
    const std::filesystem::path p = std::filesystem::weakly_canonical(paper_dir / file, ec);
    return ec ? (paper_dir / file).lexically_normal().string() : p.string();
}

// Table 5's other platforms, beside the FPGA's figures in `final` (the paper's measurements; optional).
struct OtherPlatform {
    const char* key;
    const char* name;
};
constexpr OtherPlatform kTable5OtherPlatforms[] = {{"pc", "PC"}, {"jetson_xavier_nx", "Jetson Xavier NX"}};

constexpr double kSmallestPaperFigure = 1e-6;
// A row's name heads its line of paper.txt, whose figures follow it.
constexpr std::size_t kLongestRowName = 100;

// Every figure the table's rows and `final` must give, read once before any row runs, so that a
// typo in table3.yaml is one error and not a table of simulated rows thrown away.
void check_paper_table(const YAML::Node& table, const std::string& path, std::string_view text) {
    enum class Kind { text, number, integer, flag };
    auto check = [&](const YAML::Node& entry, const std::string& where, const char* key, Kind kind) {
        const YAML::Node v = entry[key];
        const int line = yaml_line(v ? v : entry, text);   // an empty value: its key's line
        if (!v) throw InputError(located(path, line, where + ": missing '" + key + "'"));
        static const char* names[] = {"a non-empty string", "a number > 0", "an integer >= 0", "true or false"};
        auto refuse = [&] {
            throw InputError(located(path, line, where + ": '" + key + "': expected " + names[static_cast<int>(kind)] +
                                                     (v.IsScalar() ? ", got '" + v.Scalar() + "'" : std::string())));
        };
        // A quoted figure ("27.18", "true") is text that happens to read as one: a typo of the table's.
        if (kind != Kind::text && v.IsScalar() && (v.Tag() == "!" || v.Tag() == "tag:yaml.org,2002:str"))
            throw InputError(located(path, line, where + ": '" + key + "': expected " + names[static_cast<int>(kind)] +
                                                     ", got the quoted text \"" + v.Scalar() + "\" (write it without quotes)"));
        try {
            switch (kind) {
                // `file: ~` or an empty `name:` would read as the text "null" or "".
                case Kind::text:
                    if (!v.IsScalar() || v.Scalar().empty()) refuse();   // a null is no scalar
                    break;
                // A published figure: the % errors divide by it, so 0, a negative or .nan is a typo.
                case Kind::number:
                    if (const double x = v.as<double>(); !std::isfinite(x) || x <= 0) refuse();
                    // 1e-320 would be > 0 and make the model's % error infinite (paper.json null).
                    else if (x < kSmallestPaperFigure)
                        throw InputError(located(path, line, where + ": '" + key + "': expected a number of at least 1e-06 (a published "
                                                                 "figure), got '" + v.Scalar() + "'"));
                    break;
                case Kind::integer:
                    if (v.as<int>() < 0) refuse();
                    break;
                case Kind::flag: (void)v.as<bool>(); break;
            }
        } catch (const YAML::Exception&) {
            refuse();
        }
    };
    // A key the table does not know is most likely a misspelt figure, which would then be missing.
    auto known_keys = [&](const YAML::Node& entry, const std::string& where, std::initializer_list<const char*> keys) {
        for (const auto& kv : entry) {
            if (!kv.first.IsScalar())
                throw InputError(located(path, kv.first.Mark().line + 1, where + ": keys must be plain names"));
            const std::string key = kv.first.Scalar();
            if (std::none_of(keys.begin(), keys.end(), [&](const char* k) { return key == k; })) {
                throw InputError(located(path, kv.first.Mark().line + 1, where + ": unknown key '" + key + "' (the keys: " + joined(keys) + ")"));
            }
        }
    };
    if (!table.IsMap() || !table["rows"] || !table["rows"].IsSequence() || !table["final"] || !table["final"].IsMap())
        throw InputError(located(path, 0, "expected a mapping with a list 'rows' and a mapping 'final'"));
    known_keys(table, "the table", {"rows", "final"});
    for (std::size_t i = 0; i < table["rows"].size(); ++i) {
        const YAML::Node row = table["rows"][i];
        const std::string where = "row " + std::to_string(i + 1);
        if (!row.IsMap()) throw InputError(located(path, yaml_line(row, text), where + ": expected a mapping"));
        // paper_luts and paper_ffs are Table 3's, kept as data; the model estimates neither.
        known_keys(row, where, {"file", "name", "paper_ms", "paper_max_latency_clocks", "paper_bpr_percent", "paper_abs_rel",
                                "paper_luts", "paper_ffs", "paper_bram18k", "paper_dsp", "fitted"});
        for (const char* key : {"file", "name"}) check(row, where, key, Kind::text);
        // Characters, not bytes: UTF-8 continuation bytes (10xxxxxx) start none.
        const std::string& name = row["name"].Scalar();
        const auto characters = static_cast<std::size_t>(
            std::count_if(name.begin(), name.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; }));
        if (characters > kLongestRowName)
            throw InputError(located(path, row["name"].Mark().line + 1, where + ": 'name': at most " + std::to_string(kLongestRowName) +
                                                                            " characters (it heads the row's line of the table), got " +
                                                                            std::to_string(characters)));
        for (const char* key : {"paper_ms", "paper_max_latency_clocks", "paper_bpr_percent", "paper_abs_rel"})
            check(row, where, key, Kind::number);
        for (const char* key : {"paper_bram18k", "paper_dsp"}) check(row, where, key, Kind::integer);
        for (const char* key : {"paper_luts", "paper_ffs"})   // optional: data beside the table, not compared
            if (row[key]) check(row, where, key, Kind::integer);
        check(row, where, "fitted", Kind::flag);
    }
    // One row per design file (two would run into one directory) and per name ...
    const std::filesystem::path paper_dir = std::filesystem::path(path).parent_path();
    std::map<std::string, int> first_line, first_name_line;
    // Every name a row writes in --out (its two runs, and their .failed when the row fails),
    // beside those the table keeps for itself (line 0).
    std::map<std::string, int> directory_line{{kStagingDirName, 0}};
    for (const char* name : kTableFiles) directory_line.emplace(name, 0);
    for (const YAML::Node& row : table["rows"]) {
        const std::string file = row["file"].as<std::string>();
        const auto [it, fresh] = first_line.emplace(row_file_identity(paper_dir, file), row["file"].Mark().line + 1);
        if (!fresh)
            throw InputError(located(path, row["file"].Mark().line + 1, "row file '" + file + "' is listed twice (first at line " +
                                                                         std::to_string(it->second) + ")"));
        // A row runs into DIR/<its file's stem> and DIR/<stem>_worst_case: a/x.yaml and b/x.yaml
        // would share them, and so would x.yaml and x_worst_case.yaml.
        const std::string row_dir = row_directory_name(file), worst_dir = worst_case_directory_name(row_dir);
        for (const std::string& name : {row_dir, worst_dir, row_dir + kFailedSuffix, worst_dir + kFailedSuffix}) {
            const auto [taken, fresh_name] = directory_line.emplace(name, row["file"].Mark().line + 1);
            if (fresh_name) continue;
            throw InputError(located(path, row["file"].Mark().line + 1,
                                     "row file '" + file + "' writes its outputs to '" + name + "', as " +
                                         (taken->second == 0 ? std::string("plensim paper itself does")
                                                             : "the row file at line " + std::to_string(taken->second) + " does")));
        }
        const auto [named, new_name] = first_name_line.emplace(row["name"].as<std::string>(), row["name"].Mark().line + 1);
        if (!new_name)
            throw InputError(located(path, row["name"].Mark().line + 1, "row name '" + named->first + "' is given twice (first at line " +
                                                                         std::to_string(named->second) + ")"));
    }
    const YAML::Node fin = table["final"];
    // pc and jetson_xavier_nx are Table 5's other platforms, kept as data beside the FPGA's.
    known_keys(fin, "final", {"file", "paper_ms", "paper_fps", "paper_power_w", "paper_fps_per_w", "pc", "jetson_xavier_nx"});
    check(fin, "final", "file", Kind::text);
    for (const char* key : {"paper_ms", "paper_fps", "paper_power_w", "paper_fps_per_w"}) check(fin, "final", key, Kind::number);
    for (const OtherPlatform& platform : kTable5OtherPlatforms) {
        const YAML::Node figures = fin[platform.key];
        if (!figures) continue;   // optional: printed beside the FPGA's when given
        const std::string where = "final." + std::string(platform.key);
        if (!figures.IsMap()) throw InputError(located(path, yaml_line(figures, text), where + ": expected a mapping"));
        known_keys(figures, where, {"ms", "fps", "power_w", "fps_per_w"});
        for (const char* key : {"ms", "fps", "power_w", "fps_per_w"}) check(figures, where, key, Kind::number);
    }
    // ... and Table 5's design is one of them.
    if (!first_line.count(row_file_identity(paper_dir, fin["file"].as<std::string>())))
        throw InputError(located(path, fin["file"].Mark().line + 1, "final: file '" + fin["file"].as<std::string>() +
                                                                    "' is not one of the rows' files"));
}

struct StagedRun {
    std::string name;              // its directory in --out
    std::filesystem::path staged;  // where it ran
    bool finished;                 // exit 0 or 4: its report was written
};
struct TableRowRuns {
    StagedRun measured, worst_case;
};

// Every run has ended: a row both of whose runs finished replaces the earlier table's row
// directories (and drops an earlier DIR/<row>.failed); a row with a failed run leaves them as they
// were and keeps its runs as DIR/<row>.failed (paper.json says the row failed, and why); then
// paper.json and paper.txt are written. All of it or, when a step fails, none: the moves made so
// far are undone and the error names the file.
void commit_table(const std::filesystem::path& out, const std::filesystem::path& staging, const std::vector<TableRowRuns>& rows,
                  const std::string& json, const std::string& text,
                  const std::map<std::string, std::unique_ptr<sweep::DirectoryLock>>& locked_before) {
    static_assert(std::size(kTableFiles) == 2, "paper.json, then paper.txt");
    namespace fs = std::filesystem;
    const SignalsHeld held;   // the row directories and paper.json are replaced together (kernels/image_io.h)
    std::vector<std::pair<fs::path, fs::path>> moved;   // from, to; undone in reverse on a failure
    const fs::path earlier = staging / kEarlierDir;
    const auto move = [&](const fs::path& from, const fs::path& to) {
        std::error_code ec;
        fs::rename(from, to, ec);
        if (ec) throw InputError(located(to.string(), 0, "cannot move " + from.string() + " here: " + ec.message()));
        moved.emplace_back(from, to);
    };
    // A row directory is locked before it moves (unless the table locked it when it began): a
    // `plensim run` that made and locked it while the table ran would lose its files to the table
    // (InputError, and the moves so far are undone).
    std::vector<std::unique_ptr<sweep::DirectoryLock>> locked;
    const auto move_aside = [&](const std::string& name) {
        std::error_code ec;
        if (!fs::exists(fs::symlink_status(out / name, ec))) return;
        if (fs::is_directory(fs::symlink_status(out / name, ec)) && !locked_before.count(name))
            locked.push_back(std::make_unique<sweep::DirectoryLock>((out / name).string()));
        move(out / name, earlier / name);
    };
    // The table's own files are staged first, so that nothing has moved when one cannot be written.
    write_text_file_atomic((staging / kTableFiles[0]).string(), json);
    write_text_file_atomic((staging / kTableFiles[1]).string(), text);
    try {
        std::error_code ec;
        fs::create_directories(earlier, ec);
        if (ec) throw InputError(located(earlier.string(), 0, "cannot create: " + ec.message()));
        for (const TableRowRuns& row : rows) {
            const bool whole = row.measured.finished && row.worst_case.finished;
            for (const StagedRun* run : {&row.measured, &row.worst_case}) {
                const std::string failed = run->name + kFailedSuffix;
                move_aside(failed);
                if (!whole) {
                    move(run->staged, out / failed);
                    continue;
                }
                move_aside(run->name);
                move(run->staged, out / run->name);
            }
        }
        for (const char* name : kTableFiles) {
            move_aside(name);
            move(staging / name, out / name);
        }
    } catch (const InputError&) {
        for (auto it = moved.rbegin(); it != moved.rend(); ++it) {
            std::error_code ec;
            fs::rename(it->second, it->first, ec);
        }
        throw;
    }
    std::error_code ec;
    fs::remove_all(staging, ec);   // the earlier rows; left for the next table if this fails
}

}  // namespace

void register_paper_command(CLI::App& app, int& status) {
    struct Options {
        std::string out_dir = "out/paper";
        std::string paper_dir = (config_dir() / "paper").string();
        int jobs = 1;
        std::vector<std::string> only;
        std::vector<std::string> overrides;
    };
    auto opt = std::make_shared<Options>();
    CLI::App* cmd = app.add_subcommand("paper", "reproduce Table 3 and Table 5 of the paper on the embedded scene");
    cmd->add_option("--out", opt->out_dir, "output directory")->capture_default_str();
    cmd->add_option("--paper-dir", opt->paper_dir, "directory with the row designs and table3.yaml")->capture_default_str();
    cmd->add_option("-j,--jobs", opt->jobs, "rows simulated at once")->capture_default_str()->check(integer_in(1, 4096));
    cmd->add_option("--only", opt->only, "run only these row files, named as the table does or by a path (e.g. 08_memory_opt.yaml)");
    cmd->add_option("--set", opt->overrides,
                    "override a config key in every row, e.g. --set hls.maxi_latency_cycles=0 (a what-if; the "
                    "rows' fitted constants stay as they are)")
        ->allow_extra_args(false);   // one KEY=VALUE a --set (repeat it for more)
    cmd->callback([opt, &status] {
        if (opt->paper_dir.empty()) throw InputError("--paper-dir: empty; give the directory with table3.yaml and the row designs");
        const std::string table_path = opt->paper_dir + "/table3.yaml";
        // One document, no key twice, UTF-8 (kernels/yaml_file.h), then every figure checked.
        const std::string table_text = read_yaml_input(table_path, "paper table");
        const YAML::Node table = load_yaml_text(table_text, table_path, "paper table");
        check_paper_table(table, table_path, table_text);
        for (const YAML::Node& r : table["rows"]) {   // every row's design, also those --only leaves out
            std::error_code ec;
            const std::string file = r["file"].as<std::string>();
            if (!std::filesystem::is_regular_file(std::filesystem::path(opt->paper_dir) / file, ec))
                throw InputError(located(table_path, r["file"].Mark().line + 1,
                                         "row file '" + file + "' is not a file in " + opt->paper_dir));
        }
        struct Row {
            YAML::Node paper;
            std::string file;
            std::string name;   // its directory in --out
            std::string dir;    // where it runs (staging/runs/<name>)
        };
        // The rows run into a staging directory and replace the earlier table's row directories
        // only when every run has ended, so that an interrupted table leaves the earlier one whole
        // (its row directories and paper.json agreeing).
        const std::filesystem::path staging = std::filesystem::path(opt->out_dir) / kStagingDirName;
        std::vector<Row> rows;   // every design runs twice: as measured, and with worst-case trip counts
        // --only names a row file as the table does, or by a path to it (configs/paper/08_memory_opt.yaml).
        const auto names_row = [&](const std::string& want, const std::string& file) {
            const std::string row = row_file_identity(opt->paper_dir, file);
            return row_file_identity(opt->paper_dir, want) == row || row_file_identity(std::filesystem::current_path(), want) == row;
        };
        for (const YAML::Node& r : table["rows"]) {
            const std::string file = r["file"].as<std::string>();
            if (!opt->only.empty() &&
                std::none_of(opt->only.begin(), opt->only.end(), [&](const std::string& want) { return names_row(want, file); }))
                continue;
            const std::string name = row_directory_name(file);
            rows.push_back({r, file, name, (staging / kStagedRunsDir / name).string()});
        }
        for (const std::string& want : opt->only)
            if (std::none_of(rows.begin(), rows.end(), [&](const Row& r) { return names_row(want, r.file); }))
                throw InputError(table_path + ": --only " + want + ": no such row file in the table");
        // Every row's design, with the overrides, is checked before anything runs, so a missing file,
        // a YAML error, a misspelt key or a value a row refuses is one error and not a table of
        // failed rows: each loads here, and a forked child builds it on the frame the rows run on.
        if (!rows.empty()) {
            const FrameInput frame = load_frame_input(FrameInputOptions{});
            for (const Row& row : rows) {
                const config::Config cfg = load_design((std::filesystem::path(opt->paper_dir) / row.file).string(), opt->overrides);
                if (const std::string error = keys_error_in_child(cfg, frame, system::build_errors::report); !error.empty())
                    throw InputError(error);
            }
        }
        OutputDir output_dir(opt->out_dir);
        const sweep::DirectoryLock lock = output_dir.lock(opt->out_dir);   // one table at a time in a directory
        // The row directories the table will replace, locked as the table's own before anything is
        // staged: a `plensim run` writing into one of them would otherwise lose its files to the table's.
        std::map<std::string, std::unique_ptr<sweep::DirectoryLock>> row_locks;   // by name, which the commit does not lock again
        for (const Row& r : rows)
            for (const std::string& run : {r.name, worst_case_directory_name(r.name)})
                for (const std::string& name : {run, run + kFailedSuffix}) {
                    const std::filesystem::path row_dir = std::filesystem::path(opt->out_dir) / name;
                    if (std::error_code ec; std::filesystem::is_directory(row_dir, ec))
                        row_locks.emplace(name, std::make_unique<sweep::DirectoryLock>(row_dir.string()));
                }
        // Held under the lock, a staging directory is an interrupted table's: it never committed.
        {
            std::error_code ec;
            std::filesystem::remove_all(staging, ec);
            if (!ec) std::filesystem::create_directories(staging / kStagedRunsDir, ec);
            if (ec) throw InputError(located(staging.string(), 0, "cannot prepare the table's staging directory: " + ec.message()));
        }
        const std::size_t measured_rows = rows.size();
        for (std::size_t i = 0; i < measured_rows; ++i) {
            const std::string name = worst_case_directory_name(rows[i].name);
            rows.push_back({rows[i].paper, rows[i].file, name, (staging / kStagedRunsDir / name).string()});
        }
        auto args_of = [&](std::size_t i) {
            // An absolute row file names itself (path / absolute = absolute), as the table check takes it.
            std::vector<std::string> a{"run", (std::filesystem::path(opt->paper_dir) / rows[i].file).string(), "--out", rows[i].dir};
            if (i >= measured_rows) a.insert(a.end(), {"--set", "plen_module.worst_case_trip_counts=true"});
            for (const std::string& o : opt->overrides) a.insert(a.end(), {"--set", o});
            return a;
        };
        // Run the rows, `jobs` at a time; each is an independent SystemC process.
        const std::string exe = sweep::self_exe();
        std::vector<std::unique_ptr<sweep::Child>> running(rows.size());
        const sweep::AskAllToEndOnExit ask_all_to_end{running, [](const std::unique_ptr<sweep::Child>& c) { return c.get(); }};
        std::size_t next = 0, done = 0;
        std::vector<int> exit_status(rows.size(), -1);
        // A run that finished wrote its report (exit 4: with a depth map that differs from the
        // golden model's, which report.json says); after any other exit there is none.
        const auto finished = [&](std::size_t k) { return exit_status[k] == 0 || exit_status[k] == 4; };
        while (done < rows.size()) {
            std::size_t active = 0;
            for (std::size_t i = 0; i < rows.size(); ++i) {
                if (!running[i]) continue;
                if (running[i]->poll()) {
                    exit_status[i] = running[i]->status();
                    running[i].reset();
                    ++done;
                    const std::string failure =   // a run that exited 4 finished and printed no error
                        exit_status[i] == 0 || exit_status[i] == 4 ? "" : ": " + sweep::last_line(rows[i].dir + "/stderr.txt");
                    std::fprintf(stderr, "paper: %-24s%s %s%s\n", rows[i].file.c_str(), i >= measured_rows ? " (worst case)" : "",
                                 exit_status[i] == 0 ? "done" : exit_status[i] == 4 ? "done, DEPTH MAP DIFFERS" : "FAILED",
                                 failure.c_str());
                } else {
                    ++active;
                }
            }
            while (next < rows.size() && active < static_cast<std::size_t>(std::max(1, opt->jobs))) {
                std::filesystem::create_directories(rows[next].dir);
                running[next] = std::make_unique<sweep::Child>(exe, args_of(next), rows[next].dir + "/stdout.txt",
                                                               rows[next].dir + "/stderr.txt");
                ++next;
                ++active;
            }
            if (done < rows.size()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }

        nlohmann::json out;
        out["overrides"] = opt->overrides;   // empty: the rows as configs/paper/ has them
        out["rows"] = nlohmann::json::array();
        std::string text;
        if (!opt->overrides.empty()) {
            text = "overrides in every row:";
            for (const std::string& o : opt->overrides) text += " " + o;
            text += "\n";
        }
        text += "row                    paper ms   model ms  error %  paper HLS clk  model HLS clk  err %  worst-case clk  BRAM paper/model   DSP paper/model   BPR % paper/model   AbsRel paper/model\n";
        std::string line;
        for (std::size_t i = 0; i < measured_rows; ++i) {
            auto report_of = [&](std::size_t k) { return finished(k) ? read_json(rows[k].dir + "/report.json") : nlohmann::json(); };
            const nlohmann::json j = sweep::paper_row(rows[i].paper, rows[i].file, report_of(i), report_of(i + measured_rows),
                                                      rows[i].dir + "/stderr.txt", rows[i + measured_rows].dir + "/stderr.txt");
            out["rows"].push_back(j);
            line = sweep::paper_row_line(j);
            text += line;
        }
        status = sweep::paper_table_exit_status(out["rows"]);
        // Table 5: the final design against the paper's FPGA, PC and Jetson figures.
        const YAML::Node fin = table["final"];
        const std::string final_file = row_file_identity(opt->paper_dir, fin["file"].as<std::string>());
        for (const nlohmann::json& j : out["rows"]) {
            if (row_file_identity(opt->paper_dir, j["file"].get<std::string>()) != final_file || !j.contains("model_ms")) continue;
            const double ms = j["model_ms"].get<double>(), w = j["model_power_w"].get<double>();
            out["table5"] = {{"paper_ms", fin["paper_ms"].as<double>()}, {"model_ms", ms},
                             {"paper_fps", fin["paper_fps"].as<double>()}, {"model_fps", 1000.0 / ms},
                             {"paper_power_w", fin["paper_power_w"].as<double>()}, {"model_power_w", w},
                             {"paper_fps_per_w", fin["paper_fps_per_w"].as<double>()}, {"model_fps_per_w", 1000.0 / ms / w}};
            line = sweep::formatted(
                          "\nTable 5 (FPGA MPSoC)   paper: %.0f ms, %.0f fps, %.1f W, %.2f fps/W   model: %.2f ms, %.1f fps, %.2f W, %.2f fps/W\n",
                          fin["paper_ms"].as<double>(), fin["paper_fps"].as<double>(), fin["paper_power_w"].as<double>(),
                          fin["paper_fps_per_w"].as<double>(), ms, 1000.0 / ms, w, 1000.0 / ms / w);
            text += line;
            for (const OtherPlatform& platform : kTable5OtherPlatforms) {   // the paper's, for comparison
                const YAML::Node other = fin[platform.key];
                if (!other) continue;
                out["table5"]["paper_" + std::string(platform.key)] = {
                    {"ms", other["ms"].as<double>()}, {"fps", other["fps"].as<double>()},
                    {"power_w", other["power_w"].as<double>()}, {"fps_per_w", other["fps_per_w"].as<double>()}};
                line = sweep::formatted("Table 5 (%s)   paper: %.0f ms, %.0f fps, %.1f W, %.2f fps/W\n", platform.name,
                              other["ms"].as<double>(), other["fps"].as<double>(), other["power_w"].as<double>(),
                              other["fps_per_w"].as<double>());
                text += line;
            }
        }
        out["order_of_speed"] = order_of_speed(out["rows"], text);
        std::vector<TableRowRuns> committed;
        for (std::size_t i = 0; i < measured_rows; ++i) {
            const auto run_of = [&](std::size_t k) { return StagedRun{rows[k].name, rows[k].dir, finished(k)}; };
            committed.push_back({run_of(i), run_of(i + measured_rows)});
        }
        commit_table(opt->out_dir, staging, committed, json_text(out, 2) + "\n", text, row_locks);
        std::fputs(text.c_str(), stdout);
    });
}

}  // namespace plensim::app
