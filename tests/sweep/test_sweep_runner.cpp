// apps/sweep/runner.h: what the sweep does around its point processes.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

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
