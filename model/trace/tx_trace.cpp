#include "model/trace/tx_trace.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "kernels/errors.h"
#include "kernels/image_io.h"

namespace plensim::trace {
namespace {

constexpr std::size_t file_buffer_bytes = std::size_t{1} << 20;
constexpr std::size_t max_lanes_per_track = 64;   // beyond: overlapping slices share the last lane

std::uint64_t ps_of(const sc_core::sc_time& t) {
    return static_cast<std::uint64_t>(std::llround(t / sc_core::sc_time(1, sc_core::SC_PS)));
}

}  // namespace

tx_arg tx_arg::ns(const char* key, const sc_core::sc_time& t) { return {key, kind::time_ns, ps_of(t), nullptr}; }

tx_recorder::tx_recorder(std::string path, std::uint64_t event_limit_count, growth_warning warning)
    : path_(std::move(path)), partial_path_(partial_output_path(path_)),
      buffer_(file_buffer_bytes), event_limit_count_(event_limit_count), warning_(std::move(warning)) {
    file_ = open_partial_output(path_, partial_path_, "transaction trace file");
    std::setvbuf(file_, buffer_.data(), _IOFBF, buffer_.size());
    put("{\"displayTimeUnit\":\"ns\",\"traceEvents\":[\n");
}

tx_recorder::~tx_recorder() {
    if (committed_) return;
    if (file_) std::fclose(file_);
    std::error_code ec;
    std::filesystem::remove(partial_path_, ec);
}

std::uint64_t tx_recorder::to_ps(const sc_core::sc_time& t) const { return ps_of(t); }

tx_recorder::track tx_recorder::add_track(const std::string& process, const std::string& thread) {
    auto it = std::find(processes_.begin(), processes_.end(), process);
    if (it == processes_.end()) it = processes_.insert(processes_.end(), process);
    track_state s;
    s.pid = static_cast<int>(it - processes_.begin()) + 1;
    s.thread = thread;
    tracks_.push_back(std::move(s));
    return tracks_.size() - 1;
}

void tx_recorder::emit(event e) {
    e.order = next_order_++;
    if (event_limit_count_ == 0) {
        write_event(e);
        ++events_written_;
        check_growth(bytes_written_, false);
        return;
    }
    // Keep the earliest-starting events: one that starts after all kept ones is dropped at once.
    if (kept_.size() == event_limit_count_) {
        ++events_dropped_;
        if (!starts_later{}(e, kept_.top())) return;
        bytes_held_ -= held_bytes(kept_.top());
        kept_.pop();
    }
    bytes_held_ += held_bytes(e);
    kept_.push(std::move(e));
    check_growth(bytes_held_, true);
}

std::uint64_t tx_recorder::held_bytes(const event& e) {
    return sizeof(event) + e.name.capacity() + e.args_json.capacity();
}

void tx_recorder::check_growth(std::uint64_t bytes, bool held_in_memory) {
    if (warned_ || warning_.bytes == 0 || bytes < warning_.bytes || !warning_.warn) return;
    warned_ = true;
    warning_.warn({bytes, held_in_memory ? static_cast<std::uint64_t>(kept_.size()) : events_written_, held_in_memory,
                   sc_core::sc_time_stamp()});
}

void tx_recorder::write_event(const event& e) {
    track_state& s = tracks_[e.t];
    // An instant sits on the track's first lane; a slice on the first lane free at its start.
    if (e.instant && s.lanes.empty()) s.lanes.push_back({next_tid_++, 0, false});
    lane& l = e.instant ? s.lanes.front() : lane_for(s, e.start_ps);
    l.used = true;
    if (!e.instant) l.end_ps = std::max(l.end_ps, e.end_ps);
    const char* head = e.instant ? "{\"ph\":\"i\",\"s\":\"t\",\"pid\":" : "{\"ph\":\"X\",\"pid\":";
    if (!first_event_) put(",\n");
    first_event_ = false;
    put(head);
    put_uint(static_cast<std::uint64_t>(s.pid));
    put(",\"tid\":");
    put_uint(static_cast<std::uint64_t>(l.tid));
    put(",\"name\":\"");
    put(e.name.c_str());
    put("\",\"ts\":");
    put_us(e.start_ps);
    if (!e.instant) {
        put(",\"dur\":");
        put_us(e.end_ps - e.start_ps);
        put(e.args_json.c_str());
    }
    put("}");
}

tx_recorder::lane& tx_recorder::lane_for(track_state& s, std::uint64_t start_ps) {
    for (lane& l : s.lanes)
        if (!l.used || l.end_ps <= start_ps) return l;
    if (s.lanes.size() < max_lanes_per_track) {
        s.lanes.push_back({next_tid_++, 0, false});
        return s.lanes.back();
    }
    return s.lanes.back();
}

void tx_recorder::slice(track t, const char* name, const sc_core::sc_time& start, const sc_core::sc_time& end,
                        std::initializer_list<tx_arg> args) {
    const std::uint64_t start_ps = to_ps(start), end_ps = std::max(start_ps, to_ps(end));
    flush_levels_closed_before(end_ps);   // a slice is an event of the time it closes
    emit({start_ps, end_ps, 0, t, false, name, args_json(args)});
}

void tx_recorder::instant(track t, const char* name, const sc_core::sc_time& at) {
    flush_levels_closed_before(to_ps(at));
    emit({to_ps(at), to_ps(at), 0, t, true, name, {}});
}

void tx_recorder::level(track t, bool high, const sc_core::sc_time& at, const char* name) {
    track_state& s = tracks_[t];
    const std::uint64_t at_ps = to_ps(at);
    if (high) {
        if (s.level_open) return;
        if (s.level_pending && s.level_end_ps == at_ps) {   // closed and reopened in one time step
            s.level_pending = false;
            --pending_levels_;
            s.level_open = true;
            return;
        }
        flush_levels_closed_before(at_ps);
        flush_level(s);
        s.level_open = true;
        s.level_name = name;
        s.level_start_ps = at_ps;
    } else if (s.level_open) {
        flush_levels_closed_before(at_ps);
        s.level_open = false;
        s.level_pending = true;
        ++pending_levels_;
        s.level_end_ps = at_ps;
    }
}

void tx_recorder::flush_levels_closed_before(std::uint64_t ps) {
    if (pending_levels_ == 0) return;
    for (track_state& s : tracks_)
        if (s.level_pending && s.level_end_ps < ps) flush_level(s);
}

void tx_recorder::flush_level(track_state& s) {
    if (!s.level_pending) return;
    s.level_pending = false;
    --pending_levels_;
    emit({s.level_start_ps, s.level_end_ps, 0, static_cast<track>(&s - tracks_.data()), false, s.level_name, {}});
}

std::string tx_recorder::args_json(std::initializer_list<tx_arg> args) {
    if (args.size() == 0) return {};
    std::string out = ",\"args\":{";
    bool first = true;
    for (const tx_arg& a : args) {
        out += first ? "\"" : ",\"";
        first = false;
        out += a.key;
        out += "\":";
        char digits[32];
        switch (a.type) {
            case tx_arg::kind::unsigned_int: {
                const auto r = std::to_chars(digits, digits + sizeof digits, a.value);
                out.append(digits, r.ptr);
                break;
            }
            case tx_arg::kind::hex: {
                const auto r = std::to_chars(digits, digits + sizeof digits, a.value, 16);
                out += "\"0x";
                out.append(digits, r.ptr);
                out += "\"";
                break;
            }
            case tx_arg::kind::time_ns: {   // ps -> ns with 3 decimals
                const int n = std::snprintf(digits, sizeof digits, "%llu.%03llu", static_cast<unsigned long long>(a.value / 1000),
                                            static_cast<unsigned long long>(a.value % 1000));
                if (n > 0) out.append(digits, static_cast<std::size_t>(n));
                break;
            }
            case tx_arg::kind::text:
                out += "\"";
                out += a.text_value;
                out += "\"";
                break;
        }
    }
    return out + "}";
}

void tx_recorder::put(const char* s) {
    const std::size_t n = std::strlen(s);
    std::fwrite(s, 1, n, file_);
    bytes_written_ += n;
}

void tx_recorder::put_uint(std::uint64_t v) {
    char digits[24];
    const auto r = std::to_chars(digits, digits + sizeof digits - 1, v);
    *r.ptr = '\0';
    put(digits);
}

void tx_recorder::put_us(std::uint64_t ps) {
    char digits[40];
    const int n = std::snprintf(digits, sizeof digits, "%llu.%06llu", static_cast<unsigned long long>(ps / 1000000),
                                static_cast<unsigned long long>(ps % 1000000));
    if (n > 0) put(digits);
}

void tx_recorder::commit(const sc_core::sc_time& end) {
    if (committed_) return;
    finish(end);
    std::error_code ec;
    std::filesystem::rename(partial_path_, path_, ec);
    if (ec) throw InputError(path_ + ": cannot write the transaction trace: " + ec.message());
    committed_ = true;
}

std::string tx_recorder::finish_unnamed(const sc_core::sc_time& end) {
    if (!committed_) finish(end);
    committed_ = true;   // the caller's file now: not removed by the destructor
    return partial_path_;
}

void tx_recorder::finish(const sc_core::sc_time& end) {
    const std::uint64_t end_ps = to_ps(end);
    for (track_state& s : tracks_) {
        if (s.level_open) {
            s.level_open = false;
            s.level_pending = true;
            ++pending_levels_;
            s.level_end_ps = std::max(end_ps, s.level_start_ps);
        }
        flush_level(s);
    }
    if (event_limit_count_ != 0) {   // the kept events in order of their start: lanes as they overlap
        std::vector<event> kept;
        kept.reserve(kept_.size());
        for (; !kept_.empty(); kept_.pop()) kept.push_back(kept_.top());
        std::sort(kept.begin(), kept.end(), starts_later{});
        for (const event& e : kept) write_event(e);
        events_written_ = kept.size();
    }
    // Track names: one process per group, one thread per lane that holds events.
    std::vector<bool> process_used(processes_.size(), false);
    std::string meta;
    auto event = [&](const nlohmann::json& e) {
        meta += first_event_ ? "" : ",\n";
        first_event_ = false;
        meta += e.dump();
    };
    for (std::size_t i = 0; i < tracks_.size(); ++i) {
        const track_state& s = tracks_[i];
        for (std::size_t k = 0; k < s.lanes.size(); ++k) {
            const lane& l = s.lanes[k];
            if (!l.used) continue;
            process_used[static_cast<std::size_t>(s.pid - 1)] = true;
            const std::string name = k == 0 ? s.thread : s.thread + " #" + std::to_string(k + 1);
            event({{"ph", "M"}, {"pid", s.pid}, {"tid", l.tid}, {"name", "thread_name"}, {"args", {{"name", name}}}});
            event({{"ph", "M"}, {"pid", s.pid}, {"tid", l.tid}, {"name", "thread_sort_index"},
                   {"args", {{"sort_index", i * max_lanes_per_track + k}}}});   // registration order, then lane
        }
    }
    for (std::size_t p = 0; p < processes_.size(); ++p) {
        if (!process_used[p]) continue;
        const int pid = static_cast<int>(p) + 1;
        event({{"ph", "M"}, {"pid", pid}, {"name", "process_name"}, {"args", {{"name", processes_[p]}}}});
        event({{"ph", "M"}, {"pid", pid}, {"name", "process_sort_index"}, {"args", {{"sort_index", pid}}}});
    }
    const nlohmann::json other = {{"generator", "plensim run --trace-tx"},
                                  {"time_unit", "ts and dur in microseconds, ps resolution"},
                                  {"events", events_written_},
                                  {"event_limit", event_limit_count_},
                                  {"events_dropped", events_dropped_},
                                  {"truncated", events_dropped_ > 0}};
    meta += "\n],\n\"otherData\":" + other.dump() + "}\n";
    put(meta.c_str());

    const bool write_failed = std::ferror(file_) != 0;
    const bool close_failed = std::fclose(file_) != 0;
    file_ = nullptr;
    if (write_failed || close_failed) throw InputError(path_ + ": write error in the transaction trace");
}

}  // namespace plensim::trace
