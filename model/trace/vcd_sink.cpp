#include "model/trace/vcd_sink.h"

#include <fnmatch.h>

#include <algorithm>
#include <utility>

#include "kernels/errors.h"

namespace plensim::trace {

vcd_sink::vcd_sink(sc_core::sc_trace_file* file, std::vector<std::string> patterns)
    : file_(file), patterns_(std::move(patterns)), matched_(patterns_.size(), false) {}

bool vcd_sink::takes(const std::string& name) {
    offered_.push_back(name);
    if (patterns_.empty()) return true;
    bool taken = false;
    for (std::size_t i = 0; i < patterns_.size(); ++i)
        if (::fnmatch(patterns_[i].c_str(), name.c_str(), 0) == 0) taken = matched_[i] = true;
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

}  // namespace plensim::trace
