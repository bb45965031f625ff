#pragma once
// Transaction trace (`plensim run --trace-tx FILE.json`): Chrome / Perfetto trace-event JSON,
// `{"traceEvents": [...]}`, readable by ui.perfetto.dev and chrome://tracing.
//
// A *track* is a named row (a trace-event thread) inside a named group (a trace-event process):
// "Plen-Module" / "census", "S_AXI_HP0_FPD" / "read", "DDR4" / "bank 5". Complete events on one
// trace-event thread must not overlap, so a track whose slices overlap (outstanding AXI commands,
// pipelined DRAM accesses) spreads them over lanes: extra threads named "read #2", "read #3", ...
// A slice goes to the first lane whose last slice has ended.
//
// Events are formatted and streamed to `<path>.partial.<pid>` as they happen (no per-event
// allocation, constant memory); commit() appends the track names and renames the file to `path`.
// A recorder destroyed without commit() (a failed run) removes its partial file: nothing is left.
// Hooks in the modules hold a `tx_recorder*`; nullptr means off and costs one pointer test.
#include <cstdint>
#include <cstdio>
#include <functional>
#include <initializer_list>
#include <queue>
#include <string>
#include <vector>

#include <systemc>

namespace plensim::trace {

// One key/value of a slice's "args"; keys and text values are string literals (not copied).
struct tx_arg {
    enum class kind { unsigned_int, hex, time_ns, text };
    const char* key;
    kind type;
    std::uint64_t value;     // unsigned_int, hex, time_ns (in ps)
    const char* text_value;  // text

    static tx_arg uint(const char* key, std::uint64_t v) { return {key, kind::unsigned_int, v, nullptr}; }
    static tx_arg hex(const char* key, std::uint64_t v) { return {key, kind::hex, v, nullptr}; }   // "0x..." string
    static tx_arg text(const char* key, const char* v) { return {key, kind::text, 0, v}; }
    // A duration or a time stamp, written in ns with ps digits.
    static tx_arg ns(const char* key, const sc_core::sc_time& t);
};

// How large a trace has grown: the bytes written to the file, or, under an event limit, the bytes
// of the events held in memory until commit.
struct trace_growth {
    std::uint64_t bytes;
    std::uint64_t events;
    bool held_in_memory;   // under an event limit
    sc_core::sc_time simulated;   // sc_time_stamp() when it was noticed
};

// Told once, when a trace passes `bytes` (0 = never): a DDR-census design records one transaction
// per census read, gigabytes of JSON (docs/traces.md), and nothing else would say so before the end.
struct growth_warning {
    std::uint64_t bytes = 0;
    std::function<void(const trace_growth&)> warn;
};

class tx_recorder {
public:
    using track = std::size_t;

    // Opens the partial file; throws InputError (naming the path) when it cannot be created.
    // event_limit_count 0 = no limit; otherwise the file keeps the event_limit_count events that
    // start first (a prefix in time: the modules book transactions ahead of simulated time, so the
    // order of recording is not the order of time), held until commit, and says how many it
    // dropped ("otherData": truncated, events_dropped). `warning` is called once when the file (or
    // the events held under a limit) passes its size.
    explicit tx_recorder(std::string path, std::uint64_t event_limit_count = 0, growth_warning warning = {});
    ~tx_recorder();
    tx_recorder(const tx_recorder&) = delete;
    tx_recorder& operator=(const tx_recorder&) = delete;

    // A row named `thread` in the group `process` (groups are created on first use, in order).
    // Tracks without events are left out of the file.
    track add_track(const std::string& process, const std::string& thread);

    // A complete event ("ph":"X") from start to end.
    void slice(track t, const char* name, const sc_core::sc_time& start, const sc_core::sc_time& end,
               std::initializer_list<tx_arg> args = {});
    // An instant event ("ph":"i", thread scope).
    void instant(track t, const char* name, const sc_core::sc_time& at);
    // A level (a stage's busy signal): true opens a slice named `name`, false closes it. Reopening
    // at the time it closed continues the same slice, as a VCD (one value per time step) shows it.
    void level(track t, bool high, const sc_core::sc_time& at, const char* name = "busy");

    // Closes open levels at `end`, writes the track names and renames the file to its path.
    // Throws InputError on a write error or when the file cannot take its name (the partial file is removed).
    void commit(const sc_core::sc_time& end);
    // As commit(), but the finished file keeps its partial name and is handed to the caller, who
    // renames it (with a run's other outputs, OutputFileSet::adopt) or removes it; returns that name.
    std::string finish_unnamed(const sc_core::sc_time& end);

    std::uint64_t events_written() const { return events_written_; }
    std::uint64_t events_dropped() const { return events_dropped_; }
    std::uint64_t bytes_written() const { return bytes_written_; }
    const std::string& path() const { return path_; }
    const std::string& partial_path() const { return partial_path_; }

private:
    struct lane {
        int tid;
        std::uint64_t end_ps;   // end of the lane's last slice
        bool used;
    };
    struct track_state {
        int pid;
        std::string thread;
        std::vector<lane> lanes;
        bool level_open = false, level_pending = false;   // pending: closed, may still reopen at level_end_ps
        const char* level_name = "busy";
        std::uint64_t level_start_ps = 0, level_end_ps = 0;
    };

    std::uint64_t to_ps(const sc_core::sc_time& t) const;
    // One event: written at once without a limit; under a limit kept among the earliest-starting.
    struct event {
        std::uint64_t start_ps, end_ps, order;
        track t;
        bool instant;
        std::string name, args_json;
    };
    struct starts_later {
        bool operator()(const event& a, const event& b) const {
            return a.start_ps != b.start_ps ? a.start_ps < b.start_ps : a.order < b.order;
        }
    };
    void emit(event e);
    void write_event(const event& e);
    static std::string args_json(std::initializer_list<tx_arg> args);
    static std::uint64_t held_bytes(const event& e);   // what a kept event costs in memory, roughly
    lane& lane_for(track_state& s, std::uint64_t start_ps);
    void flush_level(track_state& s);
    // Closes open levels, writes the pending events and the track names, closes the file.
    void finish(const sc_core::sc_time& end);
    // Writes the pending levels that closed before `ps`: they can no longer reopen, and an event of
    // a later time must not take their place under the event limit.
    void flush_levels_closed_before(std::uint64_t ps);
    void put(const char* s);
    void check_growth(std::uint64_t bytes, bool held_in_memory);
    void put_us(std::uint64_t ps);   // microseconds with 6 decimals (exact ps)
    void put_uint(std::uint64_t v);

    std::string path_, partial_path_;
    std::FILE* file_ = nullptr;
    std::vector<char> buffer_;
    std::uint64_t event_limit_count_;
    std::uint64_t events_written_ = 0, events_dropped_ = 0;
    std::uint64_t bytes_written_ = 0, bytes_held_ = 0;   // bytes_held_: the kept events' approximate size
    growth_warning warning_;
    bool warned_ = false;
    std::priority_queue<event, std::vector<event>, starts_later> kept_;   // under a limit: the latest start on top
    std::uint64_t next_order_ = 0;
    std::size_t pending_levels_ = 0;   // tracks with level_pending set
    std::vector<std::string> processes_;   // index + 1 = pid
    std::vector<track_state> tracks_;
    int next_tid_ = 100;   // tids unique over the file and apart from the pids
    bool first_event_ = true, committed_ = false;
};

}  // namespace plensim::trace
