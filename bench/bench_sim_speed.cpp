// Simulation speed (issue 3, section 7): simulated PL cycles per wall second for one frame of a
// design, side by side with a bare sc_clock ticking the same number of cycles on this machine.
// SystemC elaborates once per process, so every measurement runs in a forked child.
//   bench_sim_speed [DESIGN.yaml]   (default: configs/designs/final.yaml, embedded scene)
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <systemc>

#include "apps/runtime/allocator_tuning.h"
#include "bench/in_child.h"
#include "kernels/scenes.h"
#include "kernels/synth_camera.h"
#include "model/config/config.h"
#include "model/system/plen_system.h"

namespace {

struct ticker : sc_core::sc_module {
    sc_core::sc_in<bool> clk;
    std::uint64_t ticks = 0, limit = 0;
    ticker(sc_core::sc_module_name n, std::uint64_t cycles) : sc_module(n), clk("clk"), limit(cycles) {
        SC_HAS_PROCESS(ticker);
        SC_METHOD(tick);
        sensitive << clk.pos();
        dont_initialize();
    }
    void tick() {
        if (++ticks >= limit) sc_core::sc_stop();
    }
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
    plensim::runtime::tune_allocator();   // as the plensim CLI runs
    setenv("SYSTEMC_DISABLE_COPYRIGHT_MESSAGE", "1", 1);
    const std::string design = argc > 1 ? argv[1] : std::string(PLENSIM_SOURCE_DIR) + "/configs/designs/final.yaml";
    const std::string cache_dir = "/tmp/plensim_bench_cache_" + std::to_string(getpid());
    auto run_once = [&] {
        using namespace plensim;
        const RenderedScene r = render_scene(builtin_scene("r5_default"));
        const auto t0 = std::chrono::steady_clock::now();
        const config::Config cfg = config::Config::load(design);
        const system::frame_outputs out = system::run_frame(cfg, {r.raw, r.calibration, r.truth, {}, cache_dir});
        const double wall = seconds_since(t0);
        return std::to_string(out.report["accelerator_cycles"].get<std::uint64_t>()) + " " + std::to_string(wall) + " " +
               std::to_string(out.report["simulation_wall_s"].get<double>());
    };
    // Each measurement in a fresh child, repeated; medians. A cold run computes the functional
    // results (and fills a fresh cache); a timing-only run takes them from that cache.
    constexpr int kRepetitions = 5;
    struct run_figures {
        std::uint64_t cycles = 0;
        double frame_wall = 0, sim_wall = 0;
    };
    auto parse = [](const std::string& text) {
        run_figures r;
        std::sscanf(text.c_str(), "%lu %lf %lf", &r.cycles, &r.frame_wall, &r.sim_wall);
        return r;
    };
    auto median = [](std::vector<double> v) {
        std::sort(v.begin(), v.end());
        return v[v.size() / 2];
    };
    std::vector<double> frame_walls, sim_walls, again_sims, clock_walls;
    std::uint64_t cycles = 0, again_cycles = 0;
    for (int i = 0; i < kRepetitions; ++i) {
        std::filesystem::remove_all(cache_dir);
        const run_figures cold = parse(plensim::bench::in_child(run_once));
        const run_figures again = parse(plensim::bench::in_child(run_once));
        cycles = cold.cycles;
        again_cycles = again.cycles;
        frame_walls.push_back(cold.frame_wall);
        sim_walls.push_back(cold.sim_wall);
        again_sims.push_back(again.sim_wall);
    }
    std::filesystem::remove_all(cache_dir);
    for (int i = 0; i < kRepetitions; ++i) {
        const std::string clock = plensim::bench::in_child([&] {
            sc_core::sc_clock clk("clk", sc_core::sc_time(5, sc_core::SC_NS));
            ticker t("ticker", cycles);
            t.clk(clk);
            const auto t0 = std::chrono::steady_clock::now();
            sc_core::sc_report_handler::set_actions(sc_core::SC_INFO, sc_core::SC_DO_NOTHING);
            sc_core::sc_start();
            return std::to_string(seconds_since(t0));
        });
        clock_walls.push_back(std::atof(clock.c_str()));
    }
    const double frame_wall = median(frame_walls), sim_wall = median(sim_walls), again_sim = median(again_sims),
                 clock_wall = median(clock_walls);
    std::printf("design            %s\n", design.c_str());
    std::printf("medians of %d runs, each in a fresh process\n", kRepetitions);
    std::printf("frame             %lu PL cycles simulated in %.3f s wall (golden check and report included): %.3g cycles/s\n",
                cycles, frame_wall, cycles / frame_wall);
    std::printf("  of which sc_start %.3f s: %.3g cycles/s\n", sim_wall, cycles / sim_wall);
    std::printf("timing-only rerun %lu PL cycles, sc_start %.3f s: %.3g cycles/s (functional results from the cache)\n",
                again_cycles, again_sim, again_cycles / again_sim);
    std::printf("bare sc_clock     %lu cycles in %.3f s wall: %.3g cycles/s\n", cycles, clock_wall, cycles / clock_wall);
    std::printf("speed-up          %.1fx (sc_start against the bare clock), %.1fx (timing-only sc_start), %.1fx (whole run)\n",
                clock_wall / sim_wall, clock_wall / again_sim, clock_wall / frame_wall);
    return 0;
}
