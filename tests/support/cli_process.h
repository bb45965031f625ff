#pragma once
// Helpers for tests that run the real `plensim` executable (PLENSIM_EXE): temporary directories,
// files, and a run with stdout and stderr captured.
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/temp_dir.h"

namespace plensim::test {

inline std::string read_file(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

inline void write_file(const std::filesystem::path& p, const std::string& text) {
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out << text;
    REQUIRE(out.good());
}

inline std::string quoted(const std::string& s) { return "'" + s + "'"; }

struct RunResult {
    int status = -1;   // exit status; 128 + signal if the process was killed by a signal
    std::string out;
    std::string err;
};

// Runs the program `exe` with `args` (already quoted), stdout and stderr captured in files of
// `dir`, no standard input; in the working directory `cwd` when given, with the extra environment
// assignments `env` ("NAME=value ...", already quoted) when given.
inline RunResult run_executable(const TempDir& dir, const std::string& exe, const std::string& args,
                                const std::string& cwd = "", const std::string& env = "") {
    const std::string out = dir / "stdout.txt", err = dir / "stderr.txt";
    const std::string cd = cwd.empty() ? "" : "cd " + quoted(cwd) + " && ";
    const std::string cmd = cd + "SYSTEMC_DISABLE_COPYRIGHT_MESSAGE=1 " + env + " " + quoted(exe) + " " + args +
                            " >" + quoted(out) + " 2>" + quoted(err) + " </dev/null";
    const int raw = std::system(cmd.c_str());
    RunResult r;
    if (raw != -1 && WIFEXITED(raw)) r.status = WEXITSTATUS(raw);
    else if (raw != -1 && WIFSIGNALED(raw)) r.status = 128 + WTERMSIG(raw);
    r.out = read_file(out);
    r.err = read_file(err);
    return r;
}

// Runs PLENSIM_EXE, the plensim of this build (see run_executable).
inline RunResult run_plensim(const TempDir& dir, const std::string& args, const std::string& cwd = "") {
    return run_executable(dir, PLENSIM_EXE, args, cwd);
}

// Runs PLENSIM_EXE with `args` (one argument each, without quotes, ' and ") under a file size
// limit of `limit_kib` KiB. With SIGXFSZ ignored (the default) a write past it fails as on a full
// disk; otherwise the signal ends the process.
inline RunResult run_plensim_file_limited(const TempDir& dir, unsigned limit_kib, const std::vector<std::string>& args,
                                          bool ignore_sigxfsz = true) {
    std::string script = std::string(ignore_sigxfsz ? "trap \"\" XFSZ; " : "") + "ulimit -f " + std::to_string(limit_kib) +
                         "; exec \"" + PLENSIM_EXE + "\"";
    for (const std::string& a : args) script += " \"" + a + "\"";
    return run_executable(dir, "/bin/sh", "-c " + plensim::test::quoted(script));
}

}  // namespace plensim::test
