#include "apps/config_dir.h"

#include <cstdlib>
#include <system_error>

namespace plensim::app {

namespace {

// <directory of this binary>/<relative path the install() rules in apps/CMakeLists.txt set>.
std::filesystem::path installed_config_dir() {
    std::error_code ec;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (ec) return {};
    const std::filesystem::path dir = (exe.parent_path() / PLENSIM_INSTALLED_CONFIGS_FROM_BINDIR).lexically_normal();
    return std::filesystem::is_directory(dir, ec) ? dir : std::filesystem::path{};
}

}  // namespace

std::filesystem::path config_dir() {
    if (const char* env = std::getenv("PLENSIM_CONFIG_DIR"); env != nullptr && *env != '\0') return env;
    if (std::filesystem::path installed = installed_config_dir(); !installed.empty()) return installed;
    return PLENSIM_SOURCE_CONFIG_DIR;
}

std::string default_design_path() { return (config_dir() / "designs" / "final.yaml").string(); }

}  // namespace plensim::app
