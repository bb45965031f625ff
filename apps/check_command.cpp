// plensim check: elaborate a design on a frame and print what the elaboration decides (resources,
// the resolved `auto` choices, the static HLS schedule) without simulating: the counterpart of an
// HLS C-synthesis report, in a fraction of a second even for the designs whose run takes minutes.
#include <cstdio>
#include <string>

#include "apps/commands.h"
#include "apps/config_dir.h"
#include "apps/frame_input.h"
#include "model/config/config.h"
#include "model/system/plen_system.h"
#include "model/system/schedule_text.h"

namespace plensim::app {

namespace {

// The report for people: resources against the device, then the loops.
std::string check_table(const nlohmann::json& r) {
    std::string t;
    char line[256];
    std::snprintf(line, sizeof line, "design            %s\n", r["design"]["name"].get<std::string>().c_str());
    t += line;
    std::snprintf(line, sizeof line, "BRAM_18K          %d of %d\n", r["bram18k"].get<int>(), r["bram18k_available"].get<int>());
    t += line;
    for (const nlohmann::json& b : r["bram_buffers"]) {
        if (b.value("register_bits", std::uint64_t{0}) > 0)   // completely partitioned: every word its own register
            std::snprintf(line, sizeof line, "  %-22s registers, %llu flip-flops (of %llu), every word at once\n",
                          b["name"].get<std::string>().c_str(), static_cast<unsigned long long>(b["register_bits"].get<std::uint64_t>()),
                          static_cast<unsigned long long>(r["ff_available"].get<std::uint64_t>()));
        else
            std::snprintf(line, sizeof line, "  %-22s %5d BRAM_18K, %4d bank%s %5d ports per cycle\n", b["name"].get<std::string>().c_str(),
                          b["bram18k"].get<int>(), b["banks"].get<int>(), b["banks"].get<int>() == 1 ? ", " : "s,",
                          b["ports_per_cycle"].get<int>());
        t += line;
    }
    std::snprintf(line, sizeof line, "DSP48E2           %d of %d\n", r["dsp48e2"].get<int>(), r["dsp48e2_available"].get<int>());
    t += line;
    if (r.contains("census_buffer_slices")) {
        const nlohmann::json& part = r["census_buffer_partition"];
        const std::string type = part.value("type", std::string());
        std::snprintf(line, sizeof line, "census buffer C0  %d slices (the targets reach %d), ", r["census_buffer_slices"].get<int>(),
                      r["census_reach_slices"].get<int>());
        t += line;
        if (type == "complete")
            t += "completely partitioned (registers)\n";
        else if (type == "none")
            t += "one bank (not partitioned)\n";
        else {
            std::snprintf(line, sizeof line, "%s banks %d slices x %d positions\n", type.c_str(), part["slices_factor"].get<int>(),
                          part["positions_factor"].get<int>());
            t += line;
        }
    }
    t += "validity          " + r["validity_lut"].get<std::string>() + "\n";
    {
        const nlohmann::json& m = r["memory"];
        std::string ports;
        for (const nlohmann::json& p : m["image_hp_ports"]) ports += (ports.empty() ? "HP" : ", HP") + std::to_string(p.get<int>());
        std::snprintf(line, sizeof line,
                      "memory            %s scan%s, census codes in %s; image %s from %s, output on HP%d; m_axi %d B wide, "
                      "bursts of %d beats, %d outstanding\n",
                      m["scan_order"].get<std::string>() == "row_major" ? "row" : "column",
                      m.value("scan_order_auto", false) ? " (auto)" : "", m["census_storage"].get<std::string>().c_str(),
                      m["image_layout"].get<std::string>() == "row_major"
                          ? "row by row"
                          : ("in blocks of " + std::to_string(m["block_columns"].get<int>()) + " columns").c_str(),
                      ports.c_str(), m["output_hp_port"].get<int>(), m["data_width_bytes"].get<int>(), m["max_burst_beats"].get<int>(),
                      m["max_outstanding"].get<int>());
        t += line;
    }
    const auto estimate = r["hls_estimate_cycles"].get<std::int64_t>();
    std::snprintf(line, sizeof line, "HLS-style estimate %lld cycles = %.3f ms at %.6g MHz (worst-case trips, fixed memory latency)\n",
                  static_cast<long long>(estimate), static_cast<double>(estimate) / (r["clock_mhz"].get<double>() * 1e3),
                  r["clock_mhz"].get<double>());
    t += line;
    t += system::schedule_table(r["schedule"]);
    return t;
}

}  // namespace

void register_check_command(CLI::App& app, int& status) {
    struct Options {
        std::string design;
        FrameInputOptions input;
        std::vector<std::string> overrides;
        bool json = false;
    };
    auto opt = std::make_shared<Options>();
    CLI::App* cmd = app.add_subcommand(
        "check", "elaborate a design on a frame without simulating: resources against the device and the HLS schedule");
    cmd->add_option("design", opt->design, "design file (default: the paper's final design, configs/designs/final.yaml)");
    add_frame_input_options(*cmd, opt->input);
    cmd->add_option("--set", opt->overrides, "override a config key, as for run")
        ->allow_extra_args(false);   // one KEY=VALUE a --set (repeat it): a design file after it stays the design
    cmd->add_flag("--json", opt->json, "print the figures as JSON (the keys report.json has for them)");
    cmd->callback([opt, &status] {
        const std::string design_path = opt->design.empty() ? default_design_path() : opt->design;
        const config::Config cfg = load_design(design_path, opt->overrides);
        const FrameInput frame = load_frame_input(opt->input);
        const system::frame_inputs in{frame.image, frame.calibration, frame.truth, frame.description};
        nlohmann::json r = system::describe_design(cfg, in);   // InputError when it does not fit: exit 2
        r["design"]["file"] = design_path;
        print_input_warnings(frame);
        warn_of_design_notes(r);
        const std::string text = opt->json ? json_text(r, 2) + "\n" : check_table(r);
        std::fputs(text.c_str(), stdout);
        status = 0;
    });
}

}  // namespace plensim::app
