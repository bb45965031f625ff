// plensim run: one frame through the SystemC/TLM model of the ZCU102 with the Plen-Module.
#include <filesystem>

#include "apps/cli_checks.h"
#include "apps/commands.h"
#include "apps/sweep/dir_lock.h"
#include "apps/config_dir.h"
#include "apps/frame_input.h"
#include "apps/runtime/memory_budget.h"
#include "kernels/errors.h"
#include "kernels/image_io.h"
#include "model/config/config.h"
#include "model/system/plen_system.h"
#include "model/trace/vcd_sink.h"

namespace plensim::app {

namespace {

namespace fs = std::filesystem;

// The files a run writes into its output directory.
constexpr const char* kRunOutputFiles[] = {"report.json", "report.txt", "resolved_config.yaml", "depth.pfm", "depth.png"};

// Two outputs of one run on one path would leave only the one written last; refused before the run.
void check_distinct_outputs(const std::string& out_dir, const std::string& vcd, const std::string& trace_tx) {
    auto same = [](const std::string& a, const std::string& b) {
        std::error_code ec;
        return fs::weakly_canonical(fs::absolute(a), ec) == fs::weakly_canonical(fs::absolute(b), ec);
    };
    if (!vcd.empty() && !trace_tx.empty() && same(vcd, trace_tx))
        throw InputError("--vcd and --trace-tx name the same file '" + vcd + "'; give each its own");
    for (const auto& [option, path] : {std::pair{"--vcd", vcd}, std::pair{"--trace-tx", trace_tx}})
        for (const char* name : kRunOutputFiles)
            if (!path.empty() && same(path, (fs::path(out_dir) / name).string()))
                throw InputError(std::string(option) + " '" + path + "' is the run's own " + name + "; give it another name");
}

// A DDR-census design records one transaction per census read: its trace grows to gigabytes, and
// without this line the user learns it only when the disk (or, under a limit, memory) is full.
std::string trace_growth_warning(const std::string& path, const trace::trace_growth& g) {
    char text[400];
    const double simulated_ms = g.simulated.to_seconds() * 1e3;
    if (g.held_in_memory)
        std::snprintf(text, sizeof text,
                      "plensim: warning: %s: the %llu trace events --trace-tx-limit keeps in memory until the run ends "
                      "have passed %s (at %.3f ms of simulated time); a smaller limit holds less\n",
                      path.c_str(), static_cast<unsigned long long>(g.events), runtime::memory_size_text(g.bytes).c_str(), simulated_ms);
    else
        std::snprintf(text, sizeof text,
                      "plensim: warning: %s: the transaction trace has passed %s (%llu events by %.3f ms of simulated "
                      "time) and goes on growing; --trace-tx-limit N keeps the first N events\n",
                      path.c_str(), runtime::memory_size_text(g.bytes).c_str(), static_cast<unsigned long long>(g.events), simulated_ms);
    return text;
}

}  // namespace

void register_run_command(CLI::App& app, int& status) {
    struct Options {
        std::string design;
        FrameInputOptions input;
        std::string out_dir;
        std::string vcd;
        std::vector<std::string> vcd_signals;
        std::string trace_tx;
        std::uint64_t trace_tx_limit = 0;
        std::uint64_t trace_tx_warn_bytes = std::uint64_t{1} << 30;
        std::vector<std::string> overrides;
        std::string functional_cache;
        bool report_only = false;
    };
    auto opt = std::make_shared<Options>();
    CLI::App* cmd = app.add_subcommand("run", "simulate one frame end to end on the ZCU102 model");
    cmd->add_option("design", opt->design, "design file (default: the paper's final design, configs/designs/final.yaml)");
    add_frame_input_options(*cmd, opt->input);
    cmd->add_option("--out", opt->out_dir, "output directory")->required();
    // An empty path would be no trace at all: refused, not taken for "no trace".
    CLI::Option* vcd = cmd->add_option("--vcd", opt->vcd, "write a VCD waveform (GTKWave) of the run")->check(nonempty_path());
    cmd->add_option("--vcd-signals", opt->vcd_signals,
                    "only these signals in the VCD: shell patterns over their dotted names, comma-separated "
                    "(e.g. 'plen.*' or '*.busy,*.stalled', also under the VCD's top scope, 'SystemC.plen.*'; default every signal)")
        ->allow_extra_args(false)   // one word per --vcd-signals: a design file after it stays the positional
        ->needs(vcd);
    CLI::Option* trace_tx = cmd->add_option("--trace-tx", opt->trace_tx,
                                            "write a Chrome/Perfetto trace-event JSON of the run (stage busy, HP port and "
                                            "DDR bank transactions; open in ui.perfetto.dev)")
                                ->check(nonempty_path());
    // Without --trace-tx these would bound nothing: CLI11 refuses them ("... requires --trace-tx").
    cmd->add_option("--trace-tx-limit", opt->trace_tx_limit,
                    "keep the N transaction-trace events that start first (0 = no limit; the file says so)")
        ->check(integer_in(0, 1LL << 62))
        ->needs(trace_tx);
    cmd->add_option("--trace-tx-warn-bytes", opt->trace_tx_warn_bytes,
                    "warn on stderr once the transaction trace (or, under --trace-tx-limit, the events it holds in "
                    "memory) passes this many bytes (default 1 GiB; 0 = never)")
        ->check(integer_in(0, 1LL << 62))
        ->needs(trace_tx);
    cmd->add_flag("--report-only", opt->report_only, "write report.json and resolved_config.yaml only (sweep points)");
    cmd->add_option("--functional-cache", opt->functional_cache,
                    "directory caching the frame's functional results for timing-only re-runs");
    cmd->add_option("--set", opt->overrides, "override a config key, e.g. --set plen_module.channel_depth_slices=4")
        ->allow_extra_args(false);   // one KEY=VALUE a --set (repeat it): a design file after it stays the design
    cmd->callback([opt, &status] {
        const std::string design_path = opt->design.empty() ? default_design_path() : opt->design;
        // Split here, not by CLI11, so that an empty pattern (',') gets its own error.
        std::vector<std::string> patterns;
        for (const std::string& word : opt->vcd_signals) {
            for (std::size_t from = 0;;) {
                const std::size_t comma = word.find(',', from);
                std::string pattern = word.substr(from, comma == std::string::npos ? std::string::npos : comma - from);
                pattern.erase(0, pattern.find_first_not_of(" \t"));   // 'plen.*, *.busy' as 'plen.*,*.busy'
                pattern.erase(pattern.find_last_not_of(" \t") + 1);
                patterns.push_back(std::move(pattern));
                if (comma == std::string::npos) break;
                from = comma + 1;
            }
        }
        opt->vcd_signals = std::move(patterns);
        trace::check_vcd_patterns(opt->vcd_signals);
        const config::Config cfg = load_design(design_path, opt->overrides);
        // Through symbolic links to their files; a device or FIFO is refused (a rename would replace it).
        if (!opt->vcd.empty()) opt->vcd = output_file_target(opt->vcd, "VCD");
        if (!opt->trace_tx.empty()) opt->trace_tx = output_file_target(opt->trace_tx, "transaction trace");
        check_distinct_outputs(opt->out_dir, opt->vcd, opt->trace_tx);
        std::vector<std::string> run_files;
        std::vector<std::pair<std::string, std::string>> outputs = {{"--vcd", opt->vcd}, {"--trace-tx", opt->trace_tx}};
        for (const char* name : kRunOutputFiles) {
            run_files.push_back((fs::path(opt->out_dir) / name).string());
            outputs.emplace_back(name, run_files.back());
        }
        std::vector<std::pair<std::string, std::string>> design_files;
        for (const std::string& file : cfg.files()) design_files.emplace_back(design_files.empty() ? "design file" : "design's include", file);
        check_outputs_spare_inputs(opt->input, outputs, design_files);
        const FrameInput frame = load_frame_input(opt->input);
        system::frame_inputs in{frame.image, frame.calibration, frame.truth, frame.description, opt->functional_cache};
        OutputDir output_dir(opt->out_dir);
        const sweep::DirectoryLock output_lock = output_dir.lock(opt->out_dir);   // a second run into it would mix the two runs' files
        // The traces stream to their partial files while the simulation runs; the rest is staged at the end.
        std::vector<std::string> partial_files = system::partial_output_files(opt->vcd, opt->trace_tx);
        if (const std::string cache = system::functional_cache_staging_file(cfg, in); !cache.empty()) partial_files.push_back(cache);
        const StagedOutputs staged(run_files, partial_files);
        const std::filesystem::path dir(opt->out_dir);
        const trace::growth_warning growth{opt->trace_tx_warn_bytes, [path = opt->trace_tx](const trace::trace_growth& g) {
            std::fputs(trace_growth_warning(path, g).c_str(), stderr);
        }};
        // All of the run's files or none, the traces too: an earlier run's set stays whole until then.
        OutputFileSet files;
        const system::frame_outputs out =
            system::run_frame(cfg, in, opt->vcd, opt->trace_tx, opt->trace_tx_limit, growth, opt->vcd_signals, &files);

        print_input_warnings(frame);   // the design elaborated and ran on it: no refusal can follow
        nlohmann::json report = out.report;
        print_flat_window_warning(frame, report["depth"]["flat_window_estimates"].get<std::size_t>(),
                                  report["depth"]["metrics"]["valid_pixels"].get<std::size_t>(),
                                  report["algorithm"]["census_window"].get<int>());
        report["design"]["file"] = design_path;
        // Eq. 9 with the main-lens constants of --camera, as `depth` gives it in summary.json.
        if (frame.camera.present()) report["depth"]["object_distance"] = object_distances_warned(out.depth, frame.camera, frame.camera_file);
        warn_of_design_notes(report);
        files.add_text((dir / "resolved_config.yaml").string(), cfg.resolved_yaml(config::DumpOrigins::yes));
        if (opt->report_only) {
            // Outputs of an earlier run in this directory would pass for this run's.
            for (const char* stale : {"depth.pfm", "depth.png", "report.txt"}) files.remove_at_commit((dir / stale).string());
        } else {
            files.add_pfm((dir / "depth.pfm").string(), out.depth);
            files.add_depth_png((dir / "depth.png").string(), out.depth);
            files.add_text((dir / "report.txt").string(), out.table);
        }
        files.add_text((dir / "report.json").string(), json_text(report, 2) + "\n");
        // `plensim depth`'s summary of an earlier depth map in this directory would pass for this run's.
        files.remove_at_commit((dir / "summary.json").string());
        files.commit();
        if (!opt->report_only) std::fputs(out.table.c_str(), stdout);
        if (const auto violations = report["transactions"]["protocol_violations"].get<std::uint64_t>())
            std::fprintf(stderr, "plensim: warning: %llu AXI protocol violations in this run (the first: %s); its timing is not to be trusted\n",
                         static_cast<unsigned long long>(violations),
                         report["transactions"]["first_protocol_violation"].get<std::string>().c_str());
        std::printf("wrote %s\n", opt->out_dir.c_str());
        status = out.golden_equal ? 0 : 4;
    });
}

}  // namespace plensim::app
