#pragma once
// A fresh temporary directory per test case, removed at the end.
#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace plensim::test {

struct TempDir {
    std::filesystem::path path;
    explicit TempDir(const std::string& tag, const std::string& prefix = "plensim_test_")
        : path(std::filesystem::temp_directory_path() / (prefix + std::to_string(::getpid()) + "_" + tag)) {
        std::filesystem::remove_all(path);
        std::filesystem::create_directories(path);
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(path, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    [[nodiscard]] std::string operator/(const std::string& name) const { return (path / name).string(); }
};

}  // namespace plensim::test
