// apps/sweep/runner.h: what the sweep does around its point processes.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <filesystem>
#include <memory>
#include <vector>
#include <fstream>
#include <string>

#include "apps/runtime/interrupt_cleanup.h"
#include "apps/sweep/runner.h"
#include "tests/support/temp_dir.h"

using namespace plensim;
namespace fs = std::filesystem;

TEST_CASE("sweep runner: a timed-out point's half-written outputs are removed, nobody else's", "[sweep][runner]") {
    // SIGKILL leaves a point's staged outputs (`<name>.partial.<pid>`, kernels/image_io.h) behind.
    const test::TempDir point("timeout_point", "plensim_sweep_"), cache("timeout_cache", "plensim_sweep_");
    const auto touch = [](const fs::path& p) { std::ofstream(p) << "x"; };
    touch(point.path / "resolved_config.yaml.partial.4242");
    touch(point.path / "trace.partial.4242.vcd");                 // SystemC appends ".vcd" to a VCD's name
    touch(cache.path / "0123abcd.plf.partial.4242");
    touch(point.path / "report.json.partial.42421");              // another process: pid 42421
    touch(point.path / "report.json");                            // a finished output
    touch(point.path / "notes.partial.4242x");
    CHECK(sweep::remove_partial_outputs(4242, {point.path.string(), cache.path.string()}) == 3);
    CHECK_FALSE(fs::exists(point.path / "resolved_config.yaml.partial.4242"));
    CHECK_FALSE(fs::exists(point.path / "trace.partial.4242.vcd"));
    CHECK_FALSE(fs::exists(cache.path / "0123abcd.plf.partial.4242"));
    CHECK(fs::exists(point.path / "report.json.partial.42421"));
    CHECK(fs::exists(point.path / "report.json"));
    CHECK(fs::exists(point.path / "notes.partial.4242x"));
}

TEST_CASE("sweep runner: a directory that does not exist has no partial outputs to remove", "[sweep][runner]") {
    CHECK(sweep::remove_partial_outputs(4242, {"/nonexistent/plensim/points/0"}) == 0);
}

namespace {
// A point that, asked to end (SIGTERM), leaves a mark before it goes, as a point's interrupt
// handler removes its partial files; SIGKILL would leave none.
int sleeper_marking_sigterm(const std::string& mark) {
    static std::string mark_path;   // the handler can read only process-wide state (this child's copy)
    mark_path = mark;
    ::signal(SIGTERM, [](int) {
        const int fd = ::open(mark_path.c_str(), O_WRONLY | O_CREAT, 0644);
        if (fd >= 0) ::close(fd);
        ::_exit(0);
    });
    for (;;) ::pause();
}
}  // namespace

TEST_CASE("sweep runner: a point still running when its Child is destroyed is ended by SIGTERM, so it can clean up", "[sweep][runner]") {
    const test::TempDir dir("child_sigterm", "plensim_sweep_");
    const fs::path mark = dir.path / "ended.mark";
    {
        sweep::Child child([&] { return sleeper_marking_sigterm(mark.string()); }, (dir.path / "out").string(),
                           (dir.path / "err").string());
        ::usleep(200000);   // its handler installed
    }
    CHECK(fs::exists(mark));
}

TEST_CASE("sweep runner: children asked to end together all end on SIGTERM, each cleaning up", "[sweep][runner]") {
    // Three points asked to end before any is waited for (as a sweep torn down by an error does):
    // each one's SIGTERM handler runs and leaves its mark.
    const test::TempDir dir("children_sigterm", "plensim_sweep_");
    std::vector<std::unique_ptr<sweep::Child>> children;
    for (int i = 0; i < 3; ++i) {
        const fs::path mark = dir.path / ("ended." + std::to_string(i));
        children.push_back(std::make_unique<sweep::Child>([mark] { return sleeper_marking_sigterm(mark.string()); },
                                                          (dir.path / "out").string(), (dir.path / "err").string()));
    }
    ::usleep(200000);
    for (const auto& c : children) c->ask_to_end();
    children.clear();
    for (int i = 0; i < 3; ++i) CHECK(fs::exists(dir.path / ("ended." + std::to_string(i))));
}

TEST_CASE("sweep runner: a point ended by SIGTERM removes its own registered files and leaves the sweep's alone", "[sweep][runner]") {
    // The sweep registers its output directory and staged files for removal on a signal
    // (apps/runtime/interrupt_cleanup.h); a forked point inherits that table with the handler, so a
    // SIGTERM to the point removed the sweep's empty directories and files too.
    runtime::install_interrupt_cleanup();
    const test::TempDir dir("inherited_cleanup", "plensim_sweep_");
    const fs::path sweeps_file = dir.path / "sweep.partial.1", sweeps_directory = dir.path / "points";
    std::ofstream(sweeps_file) << "x";
    fs::create_directory(sweeps_directory);
    const runtime::RemovedOnInterrupt file_guard(sweeps_file.string(), runtime::RemovedOnInterrupt::Kind::file);
    const runtime::RemovedOnInterrupt directory_guard(sweeps_directory.string(),
                                                      runtime::RemovedOnInterrupt::Kind::empty_directory);
    // The point registers a staged file of its own, which its SIGTERM does remove.
    const fs::path points_file = dir.path / "report.json.partial.2";
    sweep::Child point(
        [&] {
            std::ofstream(points_file) << "x";
            const runtime::RemovedOnInterrupt own(points_file.string(), runtime::RemovedOnInterrupt::Kind::file);
            return ::raise(SIGTERM);
        },
        (dir.path / "out").string(), (dir.path / "err").string());
    while (!point.poll()) ::usleep(5000);
    CHECK(point.status() == 128 + SIGTERM);
    CHECK(fs::exists(sweeps_file));
    CHECK(fs::exists(sweeps_directory));
    CHECK_FALSE(fs::exists(points_file));
}
