// Streaming bandwidth of the platform model through the HP ports (model/system/hp_bandwidth.h):
// the kind of experiment the facts' DDR measurements come from (facts §3, Manev et al. FPT'19:
// ~75 % of the 17.07 GB/s peak in aggregate, best bursts 128-192 B, HP1 + HP2 slower together,
// three ports better than four). Each row is one simulation in its own process.
//   bench_hp_bandwidth [--set key=value]... [--buffer-spacing BYTES]     the table
//   bench_hp_bandwidth --ports 0,3 [--burst-bytes B] [--outstanding N] [--bytes-per-port B] [--write]
//   --set: a key of configs/platform/zcu102.yaml; --buffer-spacing: port k streams from k x BYTES
//   (default 64 MiB + 8 KiB: its own rows, and its pages one bank group on from the port before)
// The table is in docs/timing-model.md ("Streaming bandwidth").
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "apps/runtime/allocator_tuning.h"
#include "bench/in_child.h"
#include "kernels/errors.h"
#include "model/config/config.h"
#include "model/platform/platform_config.h"
#include "model/system/hp_bandwidth.h"

namespace {

using namespace plensim;

struct row {
    std::string what;
    system::hp_stream_experiment experiment;
    std::vector<std::string> overrides;   // on top of the command line's
};

row make_row(const std::string& what, const std::vector<int>& ports, unsigned burst_bytes, bool write,
             const std::vector<std::string>& overrides) {
    row r;
    r.what = what;
    r.experiment.ports = ports;
    r.experiment.burst_bytes = burst_bytes;
    r.experiment.write = write;
    r.overrides = overrides;
    return r;
}

std::string ports_text(const std::vector<int>& ports) {
    std::string s;
    for (int p : ports) s += (s.empty() ? "HP" : "+HP") + std::to_string(p);
    return s;
}

std::string run_row(const std::vector<std::string>& sets, std::uint64_t spacing_bytes, row r) {
    r.experiment.buffer_spacing_bytes = spacing_bytes;
    config::Config cfg = config::Config::load(std::string(PLENSIM_SOURCE_DIR) + "/configs/platform/zcu102.yaml");
    for (const std::string& s : r.overrides) cfg.set_assignment(s);
    for (const std::string& s : sets) cfg.set_assignment(s);   // the command line wins
    const system::hp_stream_result res = system::run_hp_stream(cfg, r.experiment);
    char line[512];
    std::string per_port;
    for (double g : res.port_gb_per_s) {
        char one[32];
        std::snprintf(one, sizeof one, " %.2f", g);
        per_port += one;
    }
    std::snprintf(line, sizeof line, "%-11s %-16s %6.1f %-5s %6u %5u %8.2f %7.1f %%  %6.3f %7.0f %7.0f  %s%s\n", r.what.c_str(),
                  ports_text(r.experiment.ports).c_str(), res.hp_clock_mhz, r.experiment.write ? "write" : "read", r.experiment.burst_bytes,
                  r.experiment.outstanding_bursts, res.aggregate_gb_per_s, 100.0 * res.aggregate_gb_per_s / res.ddr_peak_gb_per_s,
                  res.ddr_row_hit_rate, res.mean_latency_ns, res.max_latency_ns, per_port.c_str(), res.failed_bursts ? "  (failed bursts!)" : "");
    return line;
}

// One simulation per row, each in its own process; a row the model refuses prints its error, and
// the exit status is then 2.
int print_rows(const std::vector<std::string>& sets, std::uint64_t spacing_bytes, const std::vector<row>& rows) {
    std::printf("%-11s %-16s %6s %-5s %6s %5s %8s %9s  %6s %7s %7s  %s\n", "experiment", "ports", "PL MHz", "dir", "burst", "outst",
                "GB/s", "of peak", "row hit", "lat ns", "max ns", "per port GB/s");
    int status = 0;
    for (const row& r : rows) {
        const std::string out = bench::in_child([&] {
            try {
                return run_row(sets, spacing_bytes, r);
            } catch (const std::exception& e) {
                return "error: " + r.what + ": " + e.what() + "\n";
            }
        });
        if (out.empty() || out.starts_with("error: ")) status = 2;
        std::fputs(out.empty() ? "error: the child died\n" : out.c_str(), out.empty() || out.starts_with("error: ") ? stderr : stdout);
        std::fflush(stdout);
    }
    return status;
}

}  // namespace

int main(int argc, char** argv) {
    plensim::runtime::tune_allocator();
    setenv("SYSTEMC_DISABLE_COPYRIGHT_MESSAGE", "1", 1);
    CLI::App app{"Streaming bandwidth of the platform model through the HP ports (docs/timing-model.md section 8)"};
    std::vector<std::string> sets;
    std::uint64_t spacing_bytes = system::hp_stream_experiment{}.buffer_spacing_bytes;
    row custom = make_row("custom", {}, 256, false, {});
    app.add_option("--set", sets, "override a key of configs/platform/zcu102.yaml, e.g. clock.pl_clock_mhz=250");
    app.add_option("--buffer-spacing", spacing_bytes, "port k streams from k x BYTES (default 64 MiB + 8 KiB)")
        ->check(CLI::PositiveNumber);
    auto* ports_option = app.add_option("--ports", custom.experiment.ports, "run one experiment on these HP ports instead of the table")
                      ->check(CLI::Range(0, 3))
                      ->delimiter(',');
    app.add_option("--burst-bytes", custom.experiment.burst_bytes, "burst size of --ports (a power of two, 16 to 4096)")
        ->needs(ports_option);
    app.add_option("--outstanding", custom.experiment.outstanding_bursts, "bursts in flight per port of --ports")
        ->check(CLI::Range(1u, 1024u))
        ->needs(ports_option);
    app.add_option("--bytes-per-port", custom.experiment.bytes_per_port, "bytes each port of --ports streams")
        ->check(CLI::PositiveNumber)
        ->needs(ports_option);
    app.add_flag("--write", custom.experiment.write, "--ports streams writes instead of reads")->needs(ports_option);
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {   // one line and exit status 2, as plensim's own errors
        std::fprintf(stderr, "bench_hp_bandwidth: error: %s\n", e.what());
        return 2;
    }
    // Refuse a key the platform file does not have before any row runs (Config::set would add it).
    try {
        config::Config cfg = config::Config::load(std::string(PLENSIM_SOURCE_DIR) + "/configs/platform/zcu102.yaml");
        for (const std::string& s : sets) {
            const std::string key = s.substr(0, s.find('='));
            if (!cfg.has(key)) throw InputError("--set " + s + ": the platform file has no key '" + key + "'");
            cfg.set_assignment(s);
        }
        (void)platform::platform_params_from_config(cfg);   // a value the loaders refuse: one error, no row
    } catch (const std::exception& e) {
        std::fprintf(stderr, "bench_hp_bandwidth: error: %s\n", e.what());
        return 2;
    }

    std::vector<row> rows;
    if (!custom.experiment.ports.empty()) {
        rows.push_back(custom);
        return print_rows(sets, spacing_bytes, rows);
    }
    const std::vector<int> one{0}, hp0_hp3{0, 3}, hp1_hp2{1, 2}, three{0, 1, 3}, four{0, 1, 2, 3};
    const std::string pl300 = "clock.pl_clock_mhz=300";
    for (unsigned b : {64u, 128u, 256u, 1024u, 4096u}) rows.push_back(make_row("burst size", one, b, false, {}));
    for (const auto& ports : {one, hp0_hp3, hp1_hp2, three, four}) rows.push_back(make_row("ports", ports, 256, false, {}));
    for (const auto& ports : {hp0_hp3, hp1_hp2, three, four})
        rows.push_back(make_row("ports", ports, 256, false, {pl300}));
    for (unsigned b : {64u, 128u, 256u, 1024u}) rows.push_back(make_row("burst size", four, b, false, {pl300}));
    // As many in flight as a port's command queue takes: no command waits to be accepted, so none
    // is booked ahead of other ports' earlier requests (docs/timing-model.md §8).
    for (unsigned b : {128u, 1024u}) {
        row r = make_row("in flight", four, b, false, {pl300});
        r.experiment.outstanding_bursts = 8;
        rows.push_back(r);
    }
    rows.push_back(make_row("writes", one, 256, true, {}));
    rows.push_back(make_row("writes", four, 256, true, {pl300}));

    return print_rows(sets, spacing_bytes, rows);
}
