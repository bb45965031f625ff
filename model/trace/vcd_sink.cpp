#include "model/trace/vcd_sink.h"

#include <fnmatch.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <utility>

#include "kernels/errors.h"

namespace plensim::trace {

vcd_sink::vcd_sink(sc_core::sc_trace_file* file, std::vector<std::string> patterns)
    : file_(file), patterns_(std::move(patterns)), matched_(patterns_.size(), false) {}

namespace {

// Where the set opened by the `[` at `open` ends (its `]`), as glibc's fnmatch(3) reads it: a `]`
// first in the set (after its `!` or `^`) is a member, a backslash makes the next character one,
// and `[:class:]`, `[.x.]` and `[=x=]` are single members. npos: no `]` closes it, and fnmatch would
// take the `[` for the character itself.
std::size_t set_end(const std::string& p, std::size_t open) {
    std::size_t i = open + 1;
    if (i < p.size() && (p[i] == '!' || p[i] == '^')) ++i;
    if (i < p.size() && p[i] == ']') ++i;
    while (i < p.size()) {
        if (p[i] == '\\') {
            i += 2;
        } else if (p[i] == '[' && i + 1 < p.size() && (p[i + 1] == ':' || p[i + 1] == '.' || p[i + 1] == '=')) {
            const std::size_t close = p.find(std::string{p[i + 1], ']'}, i + 2);
            if (close == std::string::npos) return std::string::npos;
            i = close + 2;
        } else if (p[i] == ']') {
            return i;
        } else {
            ++i;
        }
    }
    return std::string::npos;
}

}  // namespace

void check_vcd_patterns(const std::vector<std::string>& patterns) {
    for (const std::string& p : patterns) {
        if (p.empty())
            throw InputError("--vcd-signals: an empty pattern (two commas in a row, one at an end, or only blanks); give "
                             "comma-separated patterns such as 'plen.*,*.busy'");
        for (std::size_t i = 0; i < p.size(); ++i) {
            if (p[i] == '\\') {   // the next character is itself
                ++i;
            } else if (p[i] == '[') {
                const std::size_t end = set_end(p, i);
                if (end == std::string::npos)
                    throw InputError("--vcd-signals: '" + p + "' opens a set with '[' that no ']' closes (write '\\[' for the character itself)");
                i = end;
            }
        }
    }
}

bool vcd_sink::takes(const std::string& name) {
    offered_.push_back(name);
    if (patterns_.empty()) return true;
    const std::string shown = std::string(kVcdTopScope) + "." + name;   // as a viewer shows it
    bool taken = false;
    for (std::size_t i = 0; i < patterns_.size(); ++i)
        if (::fnmatch(patterns_[i].c_str(), name.c_str(), 0) == 0 || ::fnmatch(patterns_[i].c_str(), shown.c_str(), 0) == 0)
            taken = matched_[i] = true;
    return taken;
}

void vcd_sink::check_every_pattern_matched() const {
    for (std::size_t i = 0; i < patterns_.size(); ++i) {
        if (matched_[i]) continue;
        // The scopes the signals lie in (a name up to its last dot), enough to see how they are spelt.
        std::vector<std::string> scopes;
        for (const std::string& name : offered_) {
            const std::string scope = name.substr(0, name.rfind('.'));
            if (std::find(scopes.begin(), scopes.end(), scope) == scopes.end()) scopes.push_back(scope);
        }
        std::sort(scopes.begin(), scopes.end());
        std::string listed;
        for (std::size_t n = 0; n < scopes.size(); ++n) listed += (n ? ", " : "") + scopes[n] + ".*";
        throw InputError("--vcd-signals: '" + patterns_[i] + "' matches none of the model's " + std::to_string(offered_.size()) +
                         " signals, which are " + listed + " (shell patterns, e.g. 'plen.*' or '*.busy')");
    }
}

bool append_vcd_end_time(const std::string& path, std::uint64_t end_ps) {
    std::FILE* f = std::fopen(path.c_str(), "r+b");
    if (!f) return false;
    // The last timestamp line ("#<ps>"): read back from the end in growing pieces until one holds it
    // (a time step's value changes can be many: every signal at once).
    std::fseek(f, 0, SEEK_END);
    const long size = std::ftell(f);
    std::string tail;
    std::size_t at = std::string::npos;
    for (long piece = 1 << 16; at == std::string::npos; piece *= 4) {
        const long from = size > piece ? size - piece : 0;
        tail.assign(static_cast<std::size_t>(size - from), '\0');
        std::fseek(f, from, SEEK_SET);
        tail.resize(std::fread(tail.data(), 1, tail.size(), f));
        at = tail.rfind("\n#");
        if (at == std::string::npos && tail.rfind('#', 0) == 0 && from == 0) at = 0;   // the file's first line
        else if (at != std::string::npos) ++at;                                        // past the newline
        if (from == 0) break;
    }
    const std::uint64_t last_ps = at == std::string::npos ? 0 : std::strtoull(tail.c_str() + at + 1, nullptr, 10);
    bool ok = true;
    if (end_ps > last_ps) {
        std::fseek(f, 0, SEEK_END);
        const bool ends_line = tail.empty() || tail.back() == '\n';
        ok = std::fprintf(f, "%s#%llu\n", ends_line ? "" : "\n", static_cast<unsigned long long>(end_ps)) > 0;
    }
    return std::fclose(f) == 0 && ok;
}

}  // namespace plensim::trace
