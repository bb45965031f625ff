// Where plensim finds its shipped configs/: an installed tree, PLENSIM_CONFIG_DIR, the source tree.
#include <catch2/catch.hpp>

#include "tests/support/cli_process.h"

#include <nlohmann/json.hpp>

using namespace plensim;
using test::quoted;
using test::read_file;

namespace {

std::string design_file_of(const std::string& out_dir) {
    return nlohmann::json::parse(read_file(out_dir + "/report.json"))["design"]["file"].get<std::string>();
}

}  // namespace

TEST_CASE("An installed plensim runs its default design from the installed configs", "[cli][install]") {
    test::TempDir tmp("install", "plensim_install_");
    const std::string prefix = tmp / "prefix";
    const std::string install = quoted(PLENSIM_CMAKE_COMMAND) + " --install " + quoted(PLENSIM_BUILD_DIR) +
                                " --prefix " + quoted(prefix) + " >" + quoted(tmp / "install.log") + " 2>&1";
    REQUIRE(std::system(install.c_str()) == 0);

    // From a working directory outside both trees, with no configuration named.
    const auto r = test::run_executable(tmp, prefix + "/bin/plensim", "run --report-only --out " + quoted(tmp / "out"),
                                        tmp.path.string());
    REQUIRE(r.status == 0);
    CHECK(design_file_of(tmp / "out") == prefix + "/share/plensim/configs/designs/final.yaml");

    // PLENSIM_CONFIG_DIR comes first, also for an installed binary.
    const auto overridden = test::run_executable(tmp, prefix + "/bin/plensim", "run --out " + quoted(tmp / "out2"), "",
                                                 "PLENSIM_CONFIG_DIR=" + quoted(tmp / "nowhere"));
    CHECK(overridden.status == 2);
    CHECK(overridden.err.find(tmp / "nowhere/designs/final.yaml") != std::string::npos);
}

TEST_CASE("PLENSIM_CONFIG_DIR names the configs directory the default design is read from", "[cli][install]") {
    test::TempDir tmp("envdir", "plensim_install_");
    std::filesystem::copy(std::string(PLENSIM_SOURCE_DIR) + "/configs", tmp / "configs",
                          std::filesystem::copy_options::recursive);
    const auto r = test::run_executable(tmp, PLENSIM_EXE, "run --report-only --out " + quoted(tmp / "out"), "",
                                        "PLENSIM_CONFIG_DIR=" + quoted(tmp / "configs"));
    REQUIRE(r.status == 0);
    CHECK(design_file_of(tmp / "out") == tmp / "configs/designs/final.yaml");
}

TEST_CASE("A PLENSIM_CONFIG_DIR without the default design is a one-line input error naming the file", "[cli][install]") {
    test::TempDir tmp("envmissing", "plensim_install_");
    const auto r = test::run_executable(tmp, PLENSIM_EXE, "run --out " + quoted(tmp / "out"), "",
                                        "PLENSIM_CONFIG_DIR=" + quoted(tmp / "nowhere"));
    CHECK(r.status == 2);
    CHECK(r.err.find(tmp / "nowhere/designs/final.yaml") != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK_FALSE(std::filesystem::exists(tmp / "out"));
}
