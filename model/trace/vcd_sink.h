#pragma once
// The VCD of a run and the signals that go into it (`plensim run --vcd --vcd-signals`): shell-style
// patterns over the signals' full dotted names (fnmatch(3), where `*` also crosses dots), none =
// every signal. A name may also be given under the VCD's top scope, as a viewer shows it
// (`SystemC.plen.census.busy`). Each module offers its signals through add(); a module none of whose signals is
// taken books no value changes for the trace.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <systemc>

namespace plensim::trace {

// The VCD's top scope, which SystemC's VCD writer puts every signal under and GTKWave shows.
inline constexpr const char* kVcdTopScope = "SystemC";

// InputError "--vcd-signals: ..." for a pattern that cannot select what it was meant to: an empty
// one (`plen.*,,*.busy` or `,`) or one whose `[` opens a set that no `]` closes (fnmatch would
// read the `[` as itself and the pattern would match nothing).
void check_vcd_patterns(const std::vector<std::string>& patterns);

class vcd_sink {
public:
    explicit vcd_sink(sc_core::sc_trace_file* file, std::vector<std::string> patterns = {});

    // Traces `object` as `name` if the selection takes it; whether it did.
    template <typename T>
    bool add(const T& object, const std::string& name) {
        if (!takes(name)) return false;
        sc_core::sc_trace(file_, object, name);
        ++traced_;
        return true;
    }
    // Traces a 0/1 flag kept in an int as a one-bit wire (an int traced at width 1 is signed: its
    // 1 reads as x), if the selection takes it.
    bool add_bit(const int& flag, const std::string& name) {
        if (!takes(name)) return false;
        // The unsigned view of an int object is an allowed alias ([basic.lval]); VCD width 1.
        sc_core::sc_trace(file_, reinterpret_cast<const unsigned int&>(flag), name, 1);
        ++traced_;
        return true;
    }
    // After every module has offered its signals: InputError "--vcd-signals: 'p' matches none of
    // the N signals (...)" for the first pattern that took none (a typo would give an empty VCD).
    void check_every_pattern_matched() const;
    [[nodiscard]] std::size_t signals_traced() const { return traced_; }

private:
    bool takes(const std::string& name);
    sc_core::sc_trace_file* file_;
    std::vector<std::string> patterns_;
    std::vector<bool> matched_;
    std::vector<std::string> offered_;
    std::size_t traced_ = 0;
};

// Appends the timestamp `end_ps` to the closed VCD file at `path` when its last value change is
// earlier, so that a viewer shows the whole simulation, not only up to the last change of the
// signals it holds (a --vcd-signals selection may stop changing long before the frame ends).
// False when the file cannot be read or written.
bool append_vcd_end_time(const std::string& path, std::uint64_t end_ps);

}  // namespace plensim::trace
