#include "apps/commands.h"

#include "kernels/report_json.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <string_view>
#include <filesystem>
#include <thread>
#include <unistd.h>

#include <systemc>

#include "apps/cli_checks.h"
#include "apps/frame_input.h"
#include "apps/sweep/runner.h"
#include "kernels/errors.h"
#include "model/system/plen_system.h"
#include "plensim_source_fingerprint.h"   // generated (cmake/source_fingerprint.cmake)

namespace plensim::app {

void register_commands(CLI::App& app, int& status) {
    register_depth_command(app, status);
    register_render_command(app, status);
    register_run_command(app, status);
    register_sweep_command(app, status);
    register_merge_command(app, status);
    register_paper_command(app, status);
    register_check_command(app, status);
}

namespace {
// An error message as one line a terminal shows as text: a line break becomes a space, and any
// other control character (an escape sequence from a binary file's bytes) \xNN.
std::string printable(std::string_view what) {
    std::string out;
    for (const char c : what) {
        const auto u = static_cast<unsigned char>(c);
        if (c == '\n' || c == '\r') out += ' ';
        else if (u < 0x20 || u == 0x7f) {
            char hex[5];
            std::snprintf(hex, sizeof hex, "\\x%02X", u);
            out += hex;
        } else out += c;
    }
    return out;
}

// The arguments a command did not take (an unknown option, a value too many), in command-line
// order, for the command that was parsed; empty when it took them all. CLI11 checks required
// options before extras, so `run --otu x` would otherwise only say that --out is required.
std::string unexpected_arguments(const CLI::App& app) {
    for (const CLI::App* sub : app.get_subcommands()) {
        const std::vector<std::string> extra = sub->remaining();
        if (extra.empty()) continue;
        std::string list;
        for (const std::string& a : extra) list += (list.empty() ? "" : " ") + a;
        // `--set a=1 b=2 design.yaml`: --set takes one word, so b=2 became the design and the
        // design was left over. Say how to give a second override.
        bool override_as_positional = false;
        for (const CLI::Option* opt : sub->get_options())
            if (opt->get_positional())
                for (const std::string& value : opt->results()) override_as_positional |= value.find('=') != std::string::npos;
        const bool takes_set = sub->get_option_no_throw("--set") != nullptr;
        return "'" + sub->get_name() + "' does not take '" + list + "'" +
               (takes_set && override_as_positional ? " (a --set takes one KEY=VALUE: give each override its own --set)" : "");
    }
    return {};
}
}  // namespace

int run_cli(const std::vector<std::string>& args) {
    CLI::App app{"plensim: cycle-approximate SystemC/TLM-2.0 model of the ZCU102 plenoptic depth accelerator",
                 "plensim"};
    app.require_subcommand(1);
    // The source fingerprints tell builds apart (sweep resume and merge refuse another build's rows).
    app.set_version_flag("--version", std::string("plensim ") + PLENSIM_VERSION + " (model sources " +
                                          build::kModelSources + ", kernels " + build::kKernelSources +
                                          "; SystemC " + sc_core::sc_release() + ")");
    int status = 0;
    register_commands(app, status);
    std::vector<std::string> reversed(args.rbegin(), args.rend());   // CLI11 takes the arguments reversed
    try {
        // CLI11 would only say that a subcommand is required, for an unknown command and for an
        // option that is not plensim's own (--help, --version) before any command.
        if (!args.empty() && !args.front().empty()) {
            const std::string& first = args.front();
            std::string names;
            bool known = false;
            for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
                names += (names.empty() ? "" : ", ") + sub->get_name();
                known = known || sub->get_name() == first;
            }
            if (first.front() != '-' && !known)
                throw InputError("unknown command '" + first + "' (the commands: " + names + "; see --help)");
            if (first.front() == '-' && first != "-" && first != "--" && !app.get_option_no_throw(first.substr(0, first.find('='))))
                throw InputError("unknown option '" + first + "' before a command (plensim COMMAND [OPTIONS]; the commands: " +
                                 names + "; see --help)");
            // CLI11 answers --version before it looks at the rest, which would pass unread with exit 0.
            if (first == "--version" && args.size() > 1)
                throw InputError("--version takes nothing after it, got '" + args[1] + "'");
        }
        app.parse(reversed);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        // A bad command line is bad input like any other: one line, exit status 2. An argument the
        // command does not take is named first: a misspelt option is why another is missing.
        std::string what = e.what();
        if (dynamic_cast<const CLI::RequiredError*>(&e) || dynamic_cast<const CLI::ExtrasError*>(&e))
            if (std::string unexpected = unexpected_arguments(app); !unexpected.empty()) what = std::move(unexpected);
        std::fprintf(stderr, "plensim: error: %s (see --help)\n", printable(what).c_str());
        return 2;
    } catch (const InputError& e) {
        std::fprintf(stderr, "plensim: error: %s\n", printable(e.what()).c_str());
        return 2;
    } catch (const std::bad_alloc&) {
        // A frame or design too large for this machine's memory is the input's size, not a bug.
        std::fprintf(stderr, "plensim: error: out of memory (the frame, scene or design is too large for this machine)\n");
        return 2;
    } catch (const std::exception& e) {
        // One line even for messages that span several (SystemC's reports name their source file).
        std::fprintf(stderr, "plensim: internal error: %s\n", printable(e.what()).c_str());
        return 3;
    }
    return status;
}

nlohmann::json object_distances_warned(const DepthMap& depth, const CameraConstants& camera, const std::string& camera_file) {
    nlohmann::json distances = object_distance_to_json(depth, camera);
    if (const std::string w = object_distance_warning(distances, camera, camera_file); !w.empty()) std::fprintf(stderr, "plensim: warning: %s\n", w.c_str());
    return distances;
}

void warn_of_design_notes(const nlohmann::json& report) {
    for (const nlohmann::json& note : report.value("design_notes", nlohmann::json::array()))
        std::fprintf(stderr, "plensim: warning: %s\n", printable(note.get<std::string>()).c_str());
}

config::Config load_design(const std::string& path, const std::vector<std::string>& overrides) {
    config::Config cfg = config::Config::load(path);
    for (const std::string& o : overrides) cfg.set_assignment(o);
    return cfg;
}

OutputDir::OutputDir(const std::string& dir) {
    std::error_code ec;
    // The directories create_directories() will make, deepest first, as the path spells them
    // ("a/../b" makes a and b; "." and ".." name no directory of their own).
    // A symbolic link counts as there: one whose target is missing is the user's, not a directory
    // this command made and may remove (symlink_status sets its error code for an absent path).
    const auto absent = [](const std::filesystem::path& p) {
        std::error_code not_found;
        return !std::filesystem::exists(std::filesystem::symlink_status(p, not_found));
    };
    for (std::filesystem::path p = std::filesystem::absolute(dir, ec); !ec && p.has_relative_path() && absent(p);
         p = p.parent_path()) {
        const std::string leaf = p.filename().string();
        if (leaf != "." && leaf != ".." && !leaf.empty()) created_.push_back(p);
    }
    for (const std::filesystem::path& p : created_)
        removed_on_interrupt_.push_back(
            std::make_unique<runtime::RemovedOnInterrupt>(p.string(), runtime::RemovedOnInterrupt::Kind::empty_directory));
    std::filesystem::create_directories(dir, ec);
    if (ec || !std::filesystem::is_directory(dir)) {
        remove_created();
        std::error_code link_ec;
        if (std::filesystem::is_symlink(dir, link_ec)) {
            std::error_code target_ec;
            const bool target_exists = std::filesystem::exists(dir, target_ec);
            const std::string link_target = std::filesystem::read_symlink(dir, link_ec).string();
            // A link into a loop (self -> self, a -> b -> a, x -> y -> z -> y) fails with ELOOP.
            if (target_ec == std::errc::too_many_symbolic_link_levels)
                throw InputError(located(dir, 0, "cannot create the output directory: it is a symbolic link to '" + link_target +
                                                     "', which leads into a loop of symbolic links"));
            if (!target_exists)
                throw InputError(located(dir, 0, "cannot create the output directory: it is a symbolic link to '" + link_target +
                                                     "', which does not exist"));
        }
        throw InputError(located(dir, 0, "cannot create the output directory" + (ec ? ": " + ec.message() : std::string())));
    }
}

OutputDir::~OutputDir() { remove_created(); }

sweep::DirectoryLock OutputDir::lock(const std::string& dir) {
    try {
        return sweep::DirectoryLock(dir);
    } catch (const InputError&) {
        created_.clear();
        removed_on_interrupt_.clear();
        throw;
    }
}

void OutputDir::remove_created() {
    std::error_code ec;
    for (const std::filesystem::path& p : created_)
        if (!std::filesystem::remove(p, ec) || ec) break;   // not empty (the command wrote into it), or gone
}

StagedOutputs::StagedOutputs(const std::vector<std::string>& targets, const std::vector<std::string>& partial_files) {
    for (const std::string& target : targets)
        removed_on_interrupt_.push_back(std::make_unique<runtime::RemovedOnInterrupt>(
            partial_output_path(output_file_target(target, "output")), runtime::RemovedOnInterrupt::Kind::file));
    for (const std::string& file : partial_files)
        removed_on_interrupt_.push_back(std::make_unique<runtime::RemovedOnInterrupt>(file, runtime::RemovedOnInterrupt::Kind::file));
}

std::string keys_error_in_child(const config::Config& cfg, const FrameInput& frame, system::build_errors on_build_error) {
    const std::filesystem::path err_path =
        std::filesystem::temp_directory_path() / ("plensim_keys_" + std::to_string(::getpid()) + ".txt");
    sweep::Child child(
        [&] {
            try {
                system::check_keys_read(cfg, {frame.image, frame.calibration, frame.truth, frame.description, ""}, on_build_error);
            } catch (const InputError& e) {
                std::fprintf(stderr, "%s\n", e.what());
                return 2;
            }
            return 0;
        },
        "/dev/null", err_path.string());
    while (!child.poll()) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    const std::string error = sweep::last_line(err_path.string());
    std::error_code ec;
    std::filesystem::remove(err_path, ec);
    if (child.status() == 0) return "";
    return error.empty() ? "its keys could not be checked (exit status " + std::to_string(child.status()) + ")" : error;
}

void add_algorithm_options(CLI::App& cmd, AlgorithmParams& p, std::optional<std::string>& fixed_point_spec) {
    cmd.add_option("--window", p.census_window, "census window size: 3, 5 or 7")
        ->capture_default_str()
        ->check(CLI::IsMember({3, 5, 7}));
    const std::string image_name = census_neighbourhood_name(CensusNeighbourhood::image);
    cmd.add_option_function<std::string>(
           "--census-neighbourhood",
           [&p, image_name](const std::string& v) {
               p.census_neighbourhood = v == image_name ? CensusNeighbourhood::image : CensusNeighbourhood::micro_image;
           },
           "window pixels the census compares: image (every one, Section 5.4; the default) or micro_image (the "
           "valid pixels of the centre's micro-image)")
        ->check(CLI::IsMember({image_name, std::string(census_neighbourhood_name(CensusNeighbourhood::micro_image))}));
    cmd.add_option("--l-max", p.l_max, "largest baseline searched, in lens diameters")
        ->capture_default_str()
        ->check(number_in(1.0, 8.0));
    cmd.add_option("--always-searched", p.always_searched_max_distance,
                   "distance groups up to this baseline (lens diameters) are searched without a match before them "
                   "(Section 5.2; 1.5 reads the paper's l_n > 1.73 literally)")
        ->capture_default_str()
        ->check(number_in(0.0, 8.0));
    cmd.add_option("--match-threshold", p.match_threshold_bits, "Hamming cost at or below which a target matches")
        ->capture_default_str();
    cmd.add_flag("--lens-type-ranges", p.use_lens_type_depth_range,
                 "reject estimates outside the reference lens type's depth range");
    cmd.add_option("--fixed", fixed_point_spec, "fixed-point depth arithmetic as I.F bits, e.g. 8.8 (default: float32)");
    cmd.add_option("--threads", p.threads, "worker threads of the golden model")
        ->capture_default_str()
        ->check(integer_in(1, 256));
}

void finish_algorithm_options(AlgorithmParams& p, const std::optional<std::string>& given) {
    if (given) {
        const std::string& spec = *given;
        // Two whole numbers and nothing else ("8.8x" or "8.8.8" are errors, not 8.8).
        const auto whole = [](std::string_view text, int& out) {
            const auto [stop, error] = std::from_chars(text.data(), text.data() + text.size(), out);
            return !text.empty() && error == std::errc() && stop == text.data() + text.size();
        };
        const auto dot = spec.find('.');
        const std::string_view all(spec);
        if (dot == std::string::npos || !whole(all.substr(0, dot), p.fixed_point.integer_bits) ||
            !whole(all.substr(dot + 1), p.fixed_point.fraction_bits))
            throw InputError("--fixed: expected I.F, e.g. 8.8, got '" + spec + "'");
        p.arithmetic = DepthArithmetic::fixed_point;
        // Said at the option the user typed, not as the parameters' own rule.
        if (!p.fixed_point.valid())
            throw InputError("--fixed: expected I.F with I >= 1 integer bits and I + F <= " + std::to_string(FixedPointFormat::kMaxBits) +
                             ", got '" + spec + "'");
    }
    // Said at the option, as the others are: its range follows the window's code length.
    if (const int bits = p.census_window * p.census_window - 1; p.match_threshold_bits < 0 || p.match_threshold_bits > bits)
        throw InputError("--match-threshold: expected an integer in [0, " + std::to_string(bits) + "] (the bits of a " +
                         std::to_string(p.census_window) + " x " + std::to_string(p.census_window) + " census code), got '" +
                         std::to_string(p.match_threshold_bits) + "'");
    p.validate();
}

}  // namespace plensim::app
