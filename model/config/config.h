#pragma once
// YAML configuration tree (docs/configuration.md). Parsing and emitting are yaml-cpp's; this adds
//  * `include:` (a path or a list, relative to the including file) with deep override: maps merge
//    key by key, the including file wins; values and lists replace whole;
//  * the origin (file, line) of every value, so errors read "file:line: key 'a.b': ...";
//  * typed, validated access that records which keys the model read, so check_all_used() turns
//    a misspelled key into an error instead of a silently ignored default;
//  * resolved_yaml() / hash() of the resolved tree (every run stores it; sweeps cache by hash).
// Errors in the input are plensim::InputError (kernels/errors.h), one line each.
#include "kernels/errors.h"
#include "kernels/fnv1a.h"
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <map>
#include <set>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace plensim::config {

inline constexpr const char* kCommandLineOrigin = "<command line>";

struct Origin {
    std::string file;
    int line = 0;  // 1-based; 0 = no line (command line)
    std::string to_string() const;  // "file:line" or "file"
};

// Accepted range of a numeric value; the error message spells it out (">= 1", "in [1, 16]").
template <class T>
struct Range {
    std::optional<T> min;
    std::optional<T> max;
    bool min_exclusive = false;
    Range() = default;
    Range(std::optional<T> lo, std::optional<T> hi, bool lo_exclusive = false)
        : min(lo), max(hi), min_exclusive(lo_exclusive) {}
    template <class U>
    Range(const Range<U>& other)  // NOLINT: at_least(1) also works for get<double>
        : min(other.min ? std::optional<T>(static_cast<T>(*other.min)) : std::nullopt),
          max(other.max ? std::optional<T>(static_cast<T>(*other.max)) : std::nullopt),
          min_exclusive(other.min_exclusive) {}
};
template <class T> Range<T> at_least(T lo) { return {lo, std::nullopt}; }
template <class T> Range<T> greater_than(T lo) { return {lo, std::nullopt, true}; }
template <class T> Range<T> at_most(T hi) { return {std::nullopt, hi}; }
template <class T> Range<T> between(T lo, T hi) { return {lo, hi}; }

enum class DumpOrigins { no, yes };

// A value where the configuration has a section, or a section where it has a value: the key is
// wrong whatever its value (a sweep refuses such an axis before any point runs).
class KeyShapeError : public plensim::LocatedInputError {
public:
    using plensim::LocatedInputError::LocatedInputError;
};

class Config {
public:
    Config();  // empty tree
    Config(const Config& other);
    Config& operator=(const Config& other);
    Config(Config&&) noexcept;
    Config& operator=(Config&&) noexcept;
    ~Config();

    // Loads a file and its includes. InputError for unreadable files, YAML syntax errors,
    // include cycles, keys containing '.', duplicate keys, a value overriding a section.
    static Config load(const std::filesystem::path& file);
    // Same from text; `file_name` is used in messages and as the base for relative includes.
    static Config parse(const std::string& yaml_text, const std::string& file_name);

    // Typed access; `key` is dotted ("ddr4_controller.cl_cycles"). Marks the key as used.
    // Supported T: int, long, long long, unsigned variants, double, bool, std::string and
    // std::vector of int/long/long long/double/std::string.
    template <class T> T get(std::string_view key) const;
    template <class T> T get(std::string_view key, const Range<T>& range) const;
    // The fallback when the key is absent; validated like get() when present.
    template <class T> T get_or(std::string_view key, T fallback) const;
    template <class T> T get_or(std::string_view key, T fallback, const Range<T>& range) const;
    std::string get_or(std::string_view key, const char* fallback) const {
        return get_or<std::string>(key, std::string(fallback));
    }

    template <class E>
    E get_enum(std::string_view key, std::initializer_list<std::pair<std::string_view, E>> choices) const;
    template <class E>
    E get_enum_or(std::string_view key, E fallback,
                  std::initializer_list<std::pair<std::string_view, E>> choices) const;

    // Quantities whose unit is in the key name (docs/configuration.md). The key must end in the
    // unit suffix (std::logic_error otherwise: that is a bug in the model, not in the input).
    // A latency in cycles above this is beyond any HLS core, AXI or BRAM handshake (a typo), and much
    // longer ones overflow the simulated time: every *_latency_cycles key's limit.
    static constexpr std::int64_t kMaxLatencyCycles = 1024;
    // A time: at most kMaxTimeNs whatever the range says (a latency of a millisecond is beyond
    // any memory or interconnect of the device, and much longer ones overflow the simulated time).
    static constexpr double kMaxTimeNs = 1e6;
    double get_ns(std::string_view key, const Range<double>& range = at_least(0.0)) const;       // _ns
    // A clock: 1 MHz to 100 GHz by default (a frequency beyond any device is a typo; below 1 MHz
    // the simulated frame, and the DDR refreshes within it, only grow without limit).
    static constexpr double kMaxClockMhz = 1e5;
    double get_mhz(std::string_view key, const Range<double>& range = Range<double>(1.0, kMaxClockMhz)) const;  // _mhz
    std::int64_t get_cycles(std::string_view key,
                            const Range<std::int64_t>& range = at_least<std::int64_t>(0)) const;  // _cycles
    std::int64_t get_bytes(std::string_view key,
                           const Range<std::int64_t>& range = at_least<std::int64_t>(0)) const;  // _bytes

    bool has(std::string_view key) const;
    // Child keys of a section in file order ("" = top level); empty when it does not exist.
    std::vector<std::string> keys(std::string_view section) const;
    // Where a key (value or section) came from; InputError when it does not exist.
    Origin origin(std::string_view key) const;
    // Where a value was set: for a file resolved_yaml(DumpOrigins::yes) wrote, the file:line its
    // comment names (the design or --set it was resolved from); else origin(key).
    Origin declared_origin(std::string_view key) const;
    // The design file: the one resolved_yaml's header names for a resolved file; else file().
    const std::string& design_file() const;
    // LocatedInputError "file:line: key 'a.b': message" at the key's origin: a value the reader
    // took but a rule of the model refuses.
    [[noreturn]] void fail_key(std::string_view key, const std::string& message) const;

    // Override or add a value; `value` is YAML (so "16", "true", "[1, 2]", "{a: 1}" all work).
    // Origin "<command line>". A value cannot replace a section (InputError).
    void set(std::string_view key, const std::string& value);
    // "a.b.c=value" as given on a command line or by a sweep.
    void set_assignment(std::string_view assignment);

    // InputError naming the first value (in resolved order) that no get*() read, with its file
    // and line. Call after the model read its parameters.
    void check_all_used() const;
    std::vector<std::string> unused_keys() const;

    // The resolved tree (after includes, overrides and set()) as YAML, in file order; with
    // DumpOrigins::yes every value carries a "# file:line" comment, and a closing comment block
    // lists the defaults the model used for keys no file set (get_or, get_enum_or), so the file
    // shows every value a run used and still loads as the same configuration.
    std::string resolved_yaml(DumpOrigins origins = DumpOrigins::no) const;
    // Keys sorted, no comments: the text hash() is taken of.
    std::string canonical_yaml() const;
    // FNV-1a 64 of canonical_yaml(): equal for equal resolved content, whatever the file layout.
    std::uint64_t hash() const;
    std::string hash_hex() const;  // 16 lowercase hex digits

    // The top-level file (for messages about missing keys).
    const std::string& file() const { return root_file_; }
    // Every file load() read: the design first, then its includes in the order they were read.
    const std::vector<std::string>& files() const { return files_; }

    struct Node;

private:
    const Node* find(std::string_view key) const;
    const Node& existing(std::string_view key) const;   // find(), or InputError "missing key"
    const Node& leaf(std::string_view key) const;
    [[noreturn]] void fail(const Node& node, std::string_view key, const std::string& expected) const;
    [[noreturn]] void fail_choice(std::string_view key, const std::vector<std::string>& names) const;
    void note_default(std::string_view key, std::string value_text) const;

    std::unique_ptr<Node> root_;
    std::string root_file_;
    std::vector<std::string> files_;
    mutable std::map<std::string, std::string> defaults_used_;   // key -> the fallback's YAML text
    mutable std::set<std::string> asked_;                        // keys has() was asked about
};

template <class E>
E Config::get_enum(std::string_view key, std::initializer_list<std::pair<std::string_view, E>> choices) const {
    const std::string text = get<std::string>(key);
    std::vector<std::string> names;
    for (const auto& [name, value] : choices) {
        if (name == text) return value;
        names.emplace_back(name);
    }
    fail_choice(key, names);
}

template <class E>
E Config::get_enum_or(std::string_view key, E fallback,
                      std::initializer_list<std::pair<std::string_view, E>> choices) const {
    if (has(key)) return get_enum<E>(key, choices);
    for (const auto& [name, value] : choices)
        if (value == fallback) note_default(key, std::string(name));
    return fallback;
}

// The hash of hash() (kernels/fnv1a.h).
using plensim::fnv1a64;

}  // namespace plensim::config
