// Streaming bandwidth of the platform model through the HP ports (model/system/hp_bandwidth.h):
// the kind of experiment the facts' DDR measurements come from (facts §3, Manev et al. FPT'19:
// ~75 % of the 17.07 GB/s peak in aggregate, best bursts 128-192 B, HP1 + HP2 slower together,
// three ports better than four). Each row is one simulation in its own process.
//   bench_hp_bandwidth [--set key=value]... [--buffer-spacing BYTES]
//   --set: a key of configs/platform/zcu102.yaml; --buffer-spacing: port k streams from k x BYTES
//   (default 64 MiB + 8 KiB: its own rows, and its pages one bank group on from the port before)
// The table is in docs/timing-model.md ("Streaming bandwidth").
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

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

}  // namespace

int main(int argc, char** argv) {
    plensim::runtime::tune_allocator();
    setenv("SYSTEMC_DISABLE_COPYRIGHT_MESSAGE", "1", 1);
    std::vector<std::string> sets;
    std::uint64_t spacing_bytes = (64u << 20) + (8u << 10);
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--set" && i + 1 < argc) {
            sets.push_back(argv[++i]);
        } else if (a == "--buffer-spacing" && i + 1 < argc) {
            char* end = nullptr;
            spacing_bytes = std::strtoull(argv[++i], &end, 0);
            if (*end != '\0' || spacing_bytes == 0) {
                std::fprintf(stderr, "bench_hp_bandwidth: error: --buffer-spacing: expected a byte count, got '%s'\n", argv[i]);
                return 2;
            }
        } else {
            std::fprintf(stderr, "usage: bench_hp_bandwidth [--set key=value]... [--buffer-spacing BYTES]\n");
            return 2;
        }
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

    const std::vector<int> one{0}, hp0_hp3{0, 3}, hp1_hp2{1, 2}, three{0, 1, 3}, four{0, 1, 2, 3};
    const std::string pl300 = "clock.pl_clock_mhz=300";
    std::vector<row> rows;
    for (unsigned b : {64u, 128u, 256u, 1024u, 4096u}) rows.push_back(make_row("burst size", one, b, false, {}));
    for (const auto& ports : {one, hp0_hp3, hp1_hp2, three, four}) rows.push_back(make_row("ports", ports, 256, false, {}));
    for (const auto& ports : {hp0_hp3, hp1_hp2, three, four})
        rows.push_back(make_row("ports", ports, 256, false, {pl300}));
    for (unsigned b : {64u, 128u, 256u, 1024u}) rows.push_back(make_row("burst size", four, b, false, {pl300}));
    rows.push_back(make_row("writes", one, 256, true, {}));
    rows.push_back(make_row("writes", four, 256, true, {pl300}));

    std::printf("%-11s %-16s %6s %-5s %6s %5s %8s %9s  %6s %7s %7s  %s\n", "experiment", "ports", "PL MHz", "dir", "burst", "outst",
                "GB/s", "of peak", "row hit", "lat ns", "max ns", "per port GB/s");
    for (const row& r : rows) {
        const std::string out = bench::in_child([&] {
            try {
                return run_row(sets, spacing_bytes, r);
            } catch (const std::exception& e) {
                return r.what + ": error: " + e.what() + "\n";
            }
        });
        std::fputs(out.empty() ? "(the child died)\n" : out.c_str(), stdout);
        std::fflush(stdout);
    }
    return 0;
}
