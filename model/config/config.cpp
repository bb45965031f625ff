#include "model/config/config.h"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "kernels/errors.h"
#include "kernels/image_io.h"
#include "kernels/yaml_file.h"

namespace plensim::config {

// A map (section) or a leaf (scalar, null or sequence, kept as the yaml-cpp node).
struct Config::Node {
    bool is_map = true;
    // Leaf only. Held by pointer: YAML::Node's operator= writes through to the referenced node
    // instead of rebinding, which would corrupt other copies on override. Never modified.
    std::shared_ptr<const YAML::Node> leaf;
    const YAML::Node& value() const { return *leaf; }  // leaves only (convert() sets it)
    std::vector<std::string> keys;
    std::vector<Node> children;
    Origin origin;
    // Leaf of a file resolved_yaml(DumpOrigins::yes) wrote: where the value was set before it was
    // resolved, as its "# file:line" comment says (empty file otherwise).
    Origin resolved_from;
    // Root of such a file: the design file it was resolved from, as its first line says.
    std::string resolved_design_file;
    mutable bool used = false;

    Node* child(std::string_view key) {
        for (std::size_t i = 0; i < keys.size(); ++i)
            if (keys[i] == key) return &children[i];
        return nullptr;
    }
    const Node* child(std::string_view key) const { return const_cast<Node*>(this)->child(key); }
};

namespace {

using Node = Config::Node;

std::string join(const std::string& prefix, const std::string& key) {
    return prefix.empty() ? key : prefix + "." + key;
}

std::vector<std::string> split_key(std::string_view key) {
    std::vector<std::string> parts;
    std::size_t start = 0;
    while (true) {
        const std::size_t dot = key.find('.', start);
        parts.emplace_back(key.substr(start, dot == std::string_view::npos ? std::string_view::npos : dot - start));
        if (dot == std::string_view::npos) break;
        start = dot + 1;
    }
    for (const auto& part : parts)
        if (part.empty())
            throw InputError("malformed key '" + std::string(key) + "' (a name between dots is empty)");
    return parts;
}

int line_of(const YAML::Node& node) { return node.Mark().line >= 0 ? node.Mark().line + 1 : 0; }

// The first line of a file resolved_yaml(DumpOrigins::yes) writes, before the design it resolved.
constexpr std::string_view kResolvedHeader = "# plensim resolved configuration of ";

// "file:line" or "<command line>", as Origin::to_string() writes it; nothing for other comments.
// The file is the resolved design or a YAML file it included, so a comment added by hand that
// happens to end in ":12" ("see issue:12") is no origin.
std::optional<Origin> parse_origin(const std::string& text, const std::string& design_file) {
    if (text == kCommandLineOrigin) return Origin{kCommandLineOrigin, 0};
    const std::size_t colon = text.rfind(':');
    if (colon == std::string::npos || colon == 0 || colon + 1 == text.size() ||
        text.find_first_not_of("0123456789", colon + 1) != std::string::npos)
        return std::nullopt;
    const std::string file = text.substr(0, colon);
    const auto ends_with = [&](std::string_view tail) {   // .yaml, .YAML, .Yml: case aside
        if (file.size() <= tail.size()) return false;
        for (std::size_t i = 0; i < tail.size(); ++i)
            if (std::tolower(static_cast<unsigned char>(file[file.size() - tail.size() + i])) != tail[i]) return false;
        return true;
    };
    if (file != design_file && !ends_with(".yaml") && !ends_with(".yml")) return std::nullopt;
    try {
        return Origin{text.substr(0, colon), std::stoi(text.substr(colon + 1))};
    } catch (const std::exception&) {
        return std::nullopt;
    }
}

void set_resolved_origins(Node& node, const std::string& file, const std::map<int, Origin>& by_line) {
    if (!node.is_map) {
        if (const auto it = by_line.find(node.origin.line); node.origin.file == file && it != by_line.end()) node.resolved_from = it->second;
        return;
    }
    for (Node& child : node.children) set_resolved_origins(child, file, by_line);
}

// Where the comment of a value line starts: the first "  # " outside quotes (a quoted value, or
// the origin's path after it, may hold one too); npos when there is none.
std::size_t comment_start(const std::string& line) {
    char quote = 0;
    for (std::size_t i = 0; i < line.size(); ++i) {
        const char c = line[i];
        if (quote) {
            if (quote == '"' && c == '\\') ++i;
            else if (c == quote) quote = (quote == '\'' && i + 1 < line.size() && line[i + 1] == '\'') ? (++i, quote) : 0;
        } else if ((c == '"' || c == '\'') && (i == 0 || std::string_view(" [,{").find(line[i - 1]) != std::string_view::npos)) {
            quote = c;   // a quote opens a scalar only where one begins (not "don't")
        } else if (line.compare(i, 4, "  # ") == 0) {
            return i;
        }
    }
    return std::string::npos;
}

// A file resolved_yaml(DumpOrigins::yes) wrote (its header line): each value's "  # file:line"
// comment becomes the value's resolved_from, and the header's design the tree's resolved design,
// so that a run of it notes the keys the original run noted and no others (plen_design.cpp).
void take_resolved_origins(Node& tree, const std::string& text, const std::string& file) {
    if (text.rfind(kResolvedHeader, 0) != 0) return;
    std::istringstream lines(text);
    std::string line;
    std::map<int, Origin> by_line;
    for (int number = 1; std::getline(lines, line); ++number) {
        if (!line.empty() && line.back() == '\r') line.pop_back();   // a file saved with Windows line ends
        if (number == 1) {
            tree.resolved_design_file = line.substr(kResolvedHeader.size());
            continue;
        }
        const std::size_t comment = comment_start(line);
        if (comment == std::string::npos || line.find_first_not_of(' ') == comment) continue;   // a comment line
        if (const std::optional<Origin> o = parse_origin(line.substr(comment + 4), tree.resolved_design_file)) by_line.emplace(number, *o);
    }
    set_resolved_origins(tree, file, by_line);
}

// yaml-cpp node -> our tree, checking key names. `skip` is a key left out (top-level include).
Node convert(const YAML::Node& yaml, const Origin& origin, const std::string& path,
             std::string_view skip = {}) {
    Node node;
    node.origin = origin;
    if (!yaml.IsMap()) {
        node.is_map = false;
        node.leaf = std::make_shared<const YAML::Node>(yaml);
        return node;
    }
    for (const auto& kv : yaml) {
        const Origin key_origin{origin.file, origin.line == 0 ? 0 : line_of(kv.first)};
        if (!kv.first.IsScalar())
            throw LocatedInputError(located(key_origin.file, key_origin.line, "keys must be plain names"));
        const std::string key = kv.first.Scalar();
        if (!skip.empty() && key == skip) continue;
        if (key.empty() || key.find('.') != std::string::npos)
            throw LocatedInputError(located(key_origin.file, key_origin.line,
                                     "key '" + key + "': names may not be empty or contain '.'"));
        if (const Node* first = node.child(key))
            throw LocatedInputError(located(key_origin.file, key_origin.line,
                                     "duplicate key '" + join(path, key) + "' (first at line " +
                                         std::to_string(first->origin.line) + ")"));
        node.keys.push_back(key);
        node.children.push_back(convert(kv.second, key_origin, join(path, key)));
    }
    return node;
}

// Deep override: maps merge, anything else replaces (docs/configuration.md).
void merge(Node& base, const Node& over, const std::string& path) {
    for (std::size_t i = 0; i < over.keys.size(); ++i) {
        const std::string& key = over.keys[i];
        const Node& value = over.children[i];
        Node* existing = base.child(key);
        if (!existing) {
            base.keys.push_back(key);
            base.children.push_back(value);
            continue;
        }
        const std::string full = join(path, key);
        if (existing->is_map && value.is_map) {
            merge(*existing, value, full);
        } else if (existing->is_map && value.value().IsNull()) {
            // "section:" with everything commented out overrides nothing.
        } else if (existing->is_map != value.is_map) {
            throw KeyShapeError(located(value.origin.file, value.origin.line,
                                     "key '" + full + "': cannot override a " +
                                         (existing->is_map ? "section" : "value") + " with a " +
                                         (value.is_map ? "section" : "value") + " (defined at " +
                                         existing->origin.to_string() + ")"));
        } else {
            *existing = value;
        }
    }
}

std::filesystem::path identity(const std::filesystem::path& file) {
    std::error_code ec;
    auto canonical = std::filesystem::weakly_canonical(file, ec);
    return ec ? file.lexically_normal() : canonical;
}

// A file loaded before: its tree, and how many files deep its own includes nest (1: none).
struct LoadedFile {
    Node tree;
    std::size_t height = 1;
};

// The files being loaded, outermost first (an include cycle comes back to one of them), every
// file read so far, in the order they were read, and each file already loaded: a file included
// along several paths (a diamond) is read once, or a ladder of them would take time exponential in
// its height. Loaded files are known by their path as spelled (absolute, normalised), not by the
// file it names: a file's relative includes are found beside the path it was reached by, so one
// file reached through a symbolic link elsewhere is another tree. `deepest`: how many files deep
// the walk has nested, as the depth limit counts them.
struct IncludeWalk {
    std::vector<std::filesystem::path> open;
    std::vector<std::string> read;
    std::map<std::filesystem::path, LoadedFile> loaded;
    std::size_t deepest = 0;
};

// How deep includes may nest: far beyond any design's (the paper rows nest 8 deep), and far short
// of the recursion's stack (a chain of thousands of files overflowed it).
constexpr std::size_t kMaxIncludeDepth = 100;

Node load_tree(const YAML::Node& doc, const std::string& file, IncludeWalk& chain);

// A config file's one document (the checks every YAML input shares), its errors located.
YAML::Node load_document(const std::string& text, const std::string& file) {
    try {
        return load_yaml_document(text, file, "config file");
    } catch (const InputError& e) {
        throw LocatedInputError(e.what());
    }
}

Node load_file(const std::filesystem::path& path, const Origin& included_from, IncludeWalk& chain) {
    const std::string file = path.lexically_normal().string();
    const auto id = identity(path);
    if (std::find(chain.open.begin(), chain.open.end(), id) != chain.open.end()) {
        std::string cycle;
        for (const auto& p : chain.open) cycle += p.filename().string() + " -> ";
        throw LocatedInputError(located(included_from.file, included_from.line,
                                 "include cycle: " + cycle + path.filename().string()));
    }
    const auto too_deep = [&] {
        return LocatedInputError(located(included_from.file, included_from.line,
                                         "includes nested more than " + std::to_string(kMaxIncludeDepth) + " files deep (from " +
                                             chain.open.front().filename().string() + ")"));
    };
    if (chain.open.size() >= kMaxIncludeDepth) throw too_deep();
    std::error_code spelled_ec;
    const std::filesystem::path spelled = std::filesystem::absolute(path, spelled_ec).lexically_normal();
    if (const auto done = chain.loaded.find(spelled); done != chain.loaded.end() && !included_from.file.empty()) {
        // as deep as reading it again would nest, whichever path reached it first
        if (chain.open.size() + done->second.height > kMaxIncludeDepth) throw too_deep();
        chain.deepest = std::max(chain.deepest, chain.open.size() + done->second.height);
        return done->second.tree;
    }
    std::error_code ec;
    // Asked before opening: a directory opens as an empty stream (it would read as a file with no
    // keys), a device such as /dev/zero never ends, and opening a FIFO blocks until a writer comes.
    const bool special = std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec);
    std::ifstream in;
    if (!special) in.open(path);
    if (!in || special) {
        const bool missing = !std::filesystem::exists(path, ec);
        const bool dangling = missing && std::filesystem::is_symlink(path, ec);
        const std::string msg = std::filesystem::is_directory(path, ec) ? "'" + file + "' is a directory, not a config file"
                                : special ? "'" + file + "' is not a regular file (a device or FIFO), not a config file"
                                : dangling ? "cannot open '" + file + "': a symbolic link that leads to no file (dangling, or a loop)"
                                : missing ? "cannot open '" + file + "': no such file"
                                          : "cannot open '" + file + "'";
        throw InputError(included_from.file.empty() ? msg
                                                    : located(included_from.file, included_from.line, msg));
    }
    try {
        require_text_input(file, "config file");   // an image or disk image given by mistake: not read whole
    } catch (const InputError& e) {
        if (included_from.file.empty()) throw;
        throw InputError(located(included_from.file, included_from.line, e.what()));
    }
    std::stringstream text;
    text << in.rdbuf();
    const YAML::Node doc = load_document(text.str(), file);
    chain.read.push_back(file);
    chain.open.push_back(id);
    const std::size_t level = chain.open.size(), deepest_outside = chain.deepest;
    chain.deepest = level;
    Node tree = load_tree(doc, file, chain);
    const std::size_t height = chain.deepest - level + 1;
    chain.deepest = std::max(deepest_outside, chain.deepest);
    chain.open.pop_back();
    chain.loaded.emplace(spelled, LoadedFile{tree, height});
    // Only the file loaded itself: included, a resolved file's values are the including design's
    // inheritance (and its "<command line>" comments were another run's --set).
    if (included_from.file.empty()) take_resolved_origins(tree, text.str(), file);
    return tree;
}

Node load_tree(const YAML::Node& doc, const std::string& file, IncludeWalk& chain) {
    Node result;
    result.origin = {file, 1};
    if (!doc || doc.IsNull()) return result;  // an empty file is an empty map
    if (!doc.IsMap()) throw LocatedInputError(located(file, line_of(doc), "the top level must be a mapping of sections"));
    // doc["include"] finds the first; convert() leaves every include out, so a second one would
    // be dropped without a word.
    int first_include_line = 0;
    for (const auto& kv : doc) {
        if (!kv.first.IsScalar() || kv.first.Scalar() != "include") continue;
        if (first_include_line != 0)
            throw LocatedInputError(located(file, line_of(kv.first), "duplicate key 'include' (first at line " + std::to_string(first_include_line) +
                                                                         "; give several files as one list, include: [a.yaml, b.yaml])"));
        first_include_line = line_of(kv.first);
    }

    if (const YAML::Node include = doc["include"]) {
        std::vector<YAML::Node> entries;
        if (include.IsScalar()) entries.push_back(include);
        else if (include.IsSequence()) for (const auto& e : include) entries.push_back(e);
        if (!include.IsScalar() && !include.IsSequence() && !include.IsNull())
            throw LocatedInputError(located(file, line_of(include), "include: expected a path or a list of paths"));
        // Earlier includes are overridden by later ones, all by this file (docs/configuration.md).
        for (const auto& entry : entries) {
            if (!entry.IsScalar())
                throw LocatedInputError(located(file, line_of(entry), "include: expected a path"));
            const std::filesystem::path target = std::filesystem::path(file).parent_path() / entry.Scalar();
            // A relative include names its file beside the including file, not in the working directory.
            std::error_code ec;
            if (std::filesystem::path(entry.Scalar()).is_relative() && !std::filesystem::exists(target, ec))
                throw LocatedInputError(located(file, line_of(entry), "cannot open '" + entry.Scalar() +
                                                                          "': no such file (an include is relative to the file that includes it: " +
                                                                          std::filesystem::absolute(target, ec).lexically_normal().string() + ")"));
            merge(result, load_file(target, {file, line_of(entry)}, chain), "");
        }
    }
    merge(result, convert(doc, {file, 1}, "", "include"), "");
    return result;
}

void emit(YAML::Emitter& out, const Node& node, bool sorted, bool origins) {
    if (!node.is_map) {
        if (node.value().IsSequence()) {
            // A list in flow style, [a, b]. The Flow manipulator must open the sequence itself:
            // given before a whole node it outlives it and turns the next maps into flow style.
            out << YAML::Flow << YAML::BeginSeq;
            for (const YAML::Node& element : node.value()) out << element;
            out << YAML::EndSeq;
        } else if (node.value().IsNull()) {
            out << YAML::Null;
        } else {
            out << node.value();
        }
        // A value of a resolved file keeps the origin it was resolved from.
        const Origin& from = node.resolved_from.file.empty() ? node.origin : node.resolved_from;
        if (origins && !from.file.empty()) out << YAML::Comment(from.to_string());
        return;
    }
    std::vector<std::size_t> order(node.keys.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    if (sorted)
        std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return node.keys[a] < node.keys[b]; });
    out << YAML::BeginMap;
    for (std::size_t i : order) {
        out << YAML::Key << node.keys[i] << YAML::Value;
        emit(out, node.children[i], sorted, origins);
    }
    out << YAML::EndMap;
}

void collect_unused(const Node& node, const std::string& path, std::vector<const Node*>& nodes,
                    std::vector<std::string>& keys) {
    if (!node.is_map) {
        if (!node.used) {
            nodes.push_back(&node);
            keys.push_back(path);
        }
        return;
    }
    for (std::size_t i = 0; i < node.keys.size(); ++i)
        collect_unused(node.children[i], join(path, node.keys[i]), nodes, keys);
}

// The keys of the leaves the model read.
void collect_used(const Node& node, const std::string& path, std::vector<std::string>& keys) {
    if (!node.is_map) {
        if (node.used) keys.push_back(path);
        return;
    }
    for (std::size_t i = 0; i < node.keys.size(); ++i) collect_used(node.children[i], join(path, node.keys[i]), keys);
}

// Levenshtein distance: single-character insertions, deletions and substitutions.
std::size_t edit_distance(std::string_view a, std::string_view b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diagonal = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t above = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
            diagonal = above;
        }
    }
    return row[b.size()];
}

// The keys the model reads that `unknown` was most likely meant to be, in order of the rules:
// those it is the end of (a missing section prefix: `memory.max_outstanding`); one it begins
// without the unit (`clock.pl_clock` for `clock.pl_clock_mhz`); one in its section with the same
// stem and another unit (`tras_cycles` for `tras_ns`); the nearest in spelling within two edits
// (a few more for long keys). Empty: none is near enough.
std::vector<std::string> likely_meant(const std::string& unknown, const std::vector<std::string>& known) {
    auto section_of = [](const std::string& k) { return k.substr(0, k.rfind('.') == std::string::npos ? 0 : k.rfind('.')); };
    auto stem_of = [](const std::string& k) {
        const std::string leaf = k.substr(k.rfind('.') == std::string::npos ? 0 : k.rfind('.') + 1);
        return leaf.substr(0, leaf.rfind('_'));
    };
    std::vector<std::string> ending;
    for (const std::string& k : known)
        if (k.size() > unknown.size() && k.compare(k.size() - unknown.size(), unknown.size(), unknown) == 0 &&
            k[k.size() - unknown.size() - 1] == '.')
            ending.push_back(k);
    if (!ending.empty()) return ending;
    for (const std::string& k : known)
        if (k.size() > unknown.size() + 1 && k.compare(0, unknown.size() + 1, unknown + "_") == 0 && k.find('_', unknown.size() + 1) == std::string::npos)
            return {k};
    if (unknown.rfind('_') != std::string::npos && unknown.rfind('_') > unknown.rfind('.') + 1)
        for (const std::string& k : known)
            if (section_of(k) == section_of(unknown) && stem_of(k) == stem_of(unknown) && k != unknown) return {k};
    std::string best;
    std::size_t best_distance = 2 + unknown.size() / 20 + 1;
    for (const std::string& k : known)
        if (const std::size_t d = edit_distance(unknown, k); d < best_distance) best = k, best_distance = d;
    if (best.empty()) return {};
    return {best};
}

std::string got_text(const Node& node) {
    if (node.is_map) return "a section";
    if (node.value().IsSequence()) return "a list";
    if (node.value().IsNull()) return "no value";   // `key:`, `key: ~` or `key: null`
    return "'" + node.value().Scalar() + "'";
}

// What a T looks like in a message, and how to read it.
template <class T> struct Kind;
template <class T>
    requires(std::is_integral_v<T> && !std::is_same_v<T, bool>)
struct Kind<T> {
    static std::string name() { return std::is_signed_v<T> ? "an integer" : "a non-negative integer"; }
    static std::string plural() { return "integers"; }
};
template <> struct Kind<double> {
    static std::string name() { return "a number"; }
    static std::string plural() { return "numbers"; }
};
template <> struct Kind<bool> {
    static std::string name() { return "a boolean (true/false)"; }
    static std::string plural() { return "booleans"; }
};
template <> struct Kind<std::string> {
    static std::string name() { return "a string"; }
    static std::string plural() { return "strings"; }
};
template <class T> struct Kind<std::vector<T>> {
    static std::string name() { return "a list of " + Kind<T>::plural(); }
};

template <class T> bool finite(const T& value) {
    if constexpr (std::is_floating_point_v<T>) return std::isfinite(value);
    else return true;
}

template <class T> std::string number_text(T value) {
    if constexpr (std::is_floating_point_v<T>) {
        std::ostringstream s;
        s << value;
        return s.str();
    } else {
        return std::to_string(value);
    }
}

template <class T> std::string range_text(const Range<T>& range) {
    if (range.min && range.max)
        return std::string(" in ") + (range.min_exclusive ? "(" : "[") + number_text(*range.min) + ", " +
               number_text(*range.max) + "]";
    if (range.min) return (range.min_exclusive ? " > " : " >= ") + number_text(*range.min);
    if (range.max) return " <= " + number_text(*range.max);
    return "";
}

// "an integer in [1, 16]", "a non-negative integer", "a number > 0": the kind with its range,
// without saying "non-negative" of a range that starts above 0.
template <class T> std::string expected_text(const Range<T>& range) {
    if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool> && std::is_unsigned_v<T>)
        if (range.min && *range.min > 0) return "an integer" + range_text(range);
    return Kind<T>::name() + range_text(range);
}

template <class T> bool in_range(T value, const Range<T>& range) {
    if (range.min && (range.min_exclusive ? !(value > *range.min) : value < *range.min)) return false;
    if (range.max && value > *range.max) return false;
    return true;
}

void require_suffix(std::string_view key, std::string_view suffix) {
    if (key.size() < suffix.size() || key.substr(key.size() - suffix.size()) != suffix)
        throw std::logic_error("config: key '" + std::string(key) + "' must end in '" + std::string(suffix) +
                               "' (units in key names, docs/configuration.md)");
}

}  // namespace

std::string Origin::to_string() const { return line > 0 ? file + ":" + std::to_string(line) : file; }

Config::Config() : root_(std::make_unique<Node>()) {}
Config::Config(const Config& other)
    : root_(std::make_unique<Node>(*other.root_)), root_file_(other.root_file_), files_(other.files_), defaults_used_(other.defaults_used_) {}
Config& Config::operator=(const Config& other) {
    if (this != &other) {
        root_ = std::make_unique<Node>(*other.root_);
        root_file_ = other.root_file_;
        files_ = other.files_;
        defaults_used_ = other.defaults_used_;
    }
    return *this;
}
Config::Config(Config&&) noexcept = default;
Config& Config::operator=(Config&&) noexcept = default;
Config::~Config() = default;

Config Config::load(const std::filesystem::path& file) {
    Config config;
    IncludeWalk chain;
    *config.root_ = load_file(file, {}, chain);
    config.root_file_ = file.lexically_normal().string();
    config.files_ = std::move(chain.read);
    return config;
}

Config Config::parse(const std::string& yaml_text, const std::string& file_name) {
    Config config;
    const YAML::Node doc = load_document(yaml_text, file_name);
    IncludeWalk chain{{identity(file_name)}, {}, {}, 0};
    *config.root_ = load_tree(doc, file_name, chain);
    take_resolved_origins(*config.root_, yaml_text, file_name);
    config.root_file_ = file_name;
    config.files_ = std::move(chain.read);   // the includes: the text itself is no file
    return config;
}

const Config::Node* Config::find(std::string_view key) const {
    const Node* node = root_.get();
    for (const auto& part : split_key(key)) {
        if (!node->is_map) return nullptr;
        node = node->child(part);
        if (!node) return nullptr;
    }
    return node;
}

const Config::Node& Config::leaf(std::string_view key) const {
    const Node* node = root_.get();
    std::string walked;
    for (const auto& part : split_key(key)) {
        if (!node->is_map)
            throw LocatedInputError(located(node->origin.file, node->origin.line,
                                     "key '" + walked + "' is a value, but '" + std::string(key) +
                                         "' needs it to be a section"));
        const Node* next = node->child(part);
        if (!next) {
            const Origin& where = node == root_.get() ? Origin{root_file_, 0} : node->origin;
            throw LocatedInputError(located(where.file, where.line, "missing key '" + std::string(key) + "'"));
        }
        node = next;
        walked = join(walked, part);
    }
    if (node->is_map)
        throw LocatedInputError(located(node->origin.file, node->origin.line,
                                 "key '" + std::string(key) + "': expected a value, got a section"));
    node->used = true;
    return *node;
}

void Config::fail(const Node& node, std::string_view key, const std::string& expected) const {
    throw LocatedInputError(located(node.origin.file, node.origin.line,
                             "key '" + std::string(key) + "': expected " + expected + ", got " + got_text(node)));
}

void Config::fail_key(std::string_view key, const std::string& message) const {
    throw LocatedInputError(origin(key).to_string() + ": key '" + std::string(key) + "': " + message);
}

void Config::fail_choice(std::string_view key, const std::vector<std::string>& names) const {
    std::string expected = "one of";
    for (std::size_t i = 0; i < names.size(); ++i) expected += (i ? ", '" : " '") + names[i] + "'";
    fail(leaf(key), key, expected);
}

namespace {
// Decimal digits with an optional sign: a whole number as a config value writes it.
bool is_integer_literal(const std::string& text) {
    const std::size_t digits = !text.empty() && (text[0] == '+' || text[0] == '-') ? 1 : 0;
    return digits < text.size() && text.find_first_not_of("0123456789", digits) == std::string::npos;
}
// `range` with its open ends at the type's own bounds, for a value the type cannot hold.
template <class T> Range<T> within_type(const Range<T>& range) {
    return {range.min.value_or(std::numeric_limits<T>::min()), range.max.value_or(std::numeric_limits<T>::max()),
            range.min_exclusive};
}
}  // namespace

template <class T> T Config::get(std::string_view key) const {
    const Node& node = leaf(key);
    const bool want_list = requires { typename T::value_type; } && !std::is_same_v<T, std::string>;
    if (node.value().IsSequence() != want_list || node.value().IsNull()) fail(node, key, Kind<T>::name());
    // yaml-cpp reads a leading zero as octal (023 is 19), which no config value means.
    auto octal_looking = [](const std::string& s) {
        const std::size_t digits = s.find_first_not_of("+-");
        return digits != std::string::npos && s.size() > digits + 1 && s[digits] == '0' &&
               std::isdigit(static_cast<unsigned char>(s[digits + 1]));
    };
    // One rule for integer and number keys: a number key would read 023 as 23.
    if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
        if (octal_looking(node.value().Scalar()))
            fail(node, key, Kind<T>::name() + (std::is_integral_v<T> ? " without a leading zero (YAML would read it as octal)"
                                                                    : " without a leading zero (as for integers, which YAML would read as octal)"));
    }
    if constexpr (want_list && !std::is_same_v<T, std::string>) {   // the elements of a list of integers too
        if constexpr (std::is_integral_v<typename T::value_type> && !std::is_same_v<typename T::value_type, bool>)
            for (const YAML::Node& item : node.value())
                if (item.IsScalar() && octal_looking(item.Scalar()))
                    throw LocatedInputError(located(node.origin.file, node.origin.line,
                                                    "key '" + std::string(key) + "': expected " + Kind<T>::name() +
                                                        " without leading zeros, got '" + item.Scalar() + "' (YAML would read it as octal)"));
    }
    try {
        T value = node.value().as<T>();
        if constexpr (std::is_floating_point_v<T>)
            if (!finite(value)) fail(node, key, Kind<T>::name());
        return value;
    } catch (const YAML::Exception&) {
        if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>)
            // A whole number the type cannot hold (99999999999999 for 32 bits, -1 unsigned): say its range.
            if (is_integer_literal(node.value().Scalar())) fail(node, key, expected_text(within_type(Range<T>{})));
        if constexpr (want_list) {   // the element that is not one: "got a list" said nothing
            std::size_t index = 0;
            for (const YAML::Node& item : node.value()) {
                ++index;
                try {
                    (void)item.as<typename T::value_type>();
                } catch (const YAML::Exception&) {
                    const std::string given = item.IsScalar() ? "'" + item.Scalar() + "'"
                                              : item.IsSequence() ? "a list"
                                              : item.IsMap() ? "a mapping"
                                                             : "nothing";   // ~ or null
                    throw LocatedInputError(located(node.origin.file, node.origin.line,
                                                    "key '" + std::string(key) + "': expected " + Kind<T>::name() + ", got " + given +
                                                        " as element " + std::to_string(index)));
                }
            }
        }
        fail(node, key, Kind<T>::name());
    }
}

template <class T> T Config::get(std::string_view key, const Range<T>& range) const {
    static_assert(std::is_arithmetic_v<T> && !std::is_same_v<T, bool>, "ranges apply to numbers");
    if constexpr (std::is_integral_v<T>) {
        // A whole number beyond the type is out of the key's range too: say that range, not the type's.
        const Node& node = leaf(key);
        if (node.value().IsScalar() && is_integer_literal(node.value().Scalar())) {
            const std::string& text = node.value().Scalar();
            const char* first = text.data() + (text[0] == '+' ? 1 : 0);
            T parsed{};
            const bool negative_unsigned = std::is_unsigned_v<T> && text[0] == '-';   // from_chars: invalid_argument
            if (negative_unsigned || std::from_chars(first, text.data() + text.size(), parsed).ec == std::errc::result_out_of_range) {
                // An open end is the type's own bound ("in [0, 4294967295]", not ">= 0" for 99999999999999).
                fail(node, key, expected_text(within_type(range)));
            }
        }
    }
    const T value = get<T>(key);
    if (!in_range(value, range)) fail(leaf(key), key, expected_text(range));
    return value;
}

namespace {
template <class T> std::string yaml_text(const T& value) {
    YAML::Emitter out;
    out << YAML::Flow << YAML::Node(value);
    return out.c_str();
}
}  // namespace

void Config::note_default(std::string_view key, std::string value_text) const {
    defaults_used_[std::string(key)] = std::move(value_text);
}

template <class T> T Config::get_or(std::string_view key, T fallback) const {
    if (has(key)) return get<T>(key);
    note_default(key, yaml_text(fallback));
    return fallback;
}

template <class T> T Config::get_or(std::string_view key, T fallback, const Range<T>& range) const {
    if (has(key)) return get<T>(key, range);
    note_default(key, yaml_text(fallback));
    return fallback;
}

double Config::get_ns(std::string_view key, const Range<double>& range) const {
    require_suffix(key, "_ns");
    Range<double> bounded = range;
    bounded.max = std::min(range.max.value_or(kMaxTimeNs), kMaxTimeNs);
    return get<double>(key, bounded);
}
double Config::get_mhz(std::string_view key, const Range<double>& range) const {
    require_suffix(key, "_mhz");
    return get<double>(key, range);
}
std::int64_t Config::get_cycles(std::string_view key, const Range<std::int64_t>& range) const {
    require_suffix(key, "_cycles");
    return get<std::int64_t>(key, range);
}
std::int64_t Config::get_bytes(std::string_view key, const Range<std::int64_t>& range) const {
    require_suffix(key, "_bytes");
    return get<std::int64_t>(key, range);
}

bool Config::has(std::string_view key) const {
    asked_.insert(std::string(key));   // a key the model may read (for check_all_used's suggestion)
    return find(key) != nullptr;
}

std::vector<std::string> Config::keys(std::string_view section) const {
    const Node* node = section.empty() ? root_.get() : find(section);
    if (!node || !node->is_map) return {};
    return node->keys;
}

const Config::Node& Config::existing(std::string_view key) const {
    const Node* node = find(key);
    if (!node) throw LocatedInputError(located(root_file_, 0, "missing key '" + std::string(key) + "'"));
    return *node;
}

Origin Config::origin(std::string_view key) const { return existing(key).origin; }

Origin Config::declared_origin(std::string_view key) const {
    const Node& node = existing(key);
    return node.resolved_from.file.empty() ? node.origin : node.resolved_from;
}

const std::string& Config::design_file() const {
    return root_->resolved_design_file.empty() ? root_file_ : root_->resolved_design_file;
}

void Config::set(std::string_view key, const std::string& value) {
    const Origin origin{kCommandLineOrigin, 0};
    if (const std::optional<TextFault> fault = find_non_yaml_text(std::string(key) + "=" + value))
        throw LocatedInputError(located(origin.file, 0, "--set " + std::string(key) + "=...: " + fault->what));
    YAML::Node parsed;
    try {
        std::vector<YAML::Node> docs = YAML::LoadAll(value);
        if (docs.size() > 1)
            throw LocatedInputError(located(origin.file, 0, "key '" + std::string(key) + "': '" + value +
                                                                "' holds a second YAML document ('---'); a value is one"));
        if (!docs.empty()) parsed = docs.front();
    } catch (const YAML::DeepRecursion&) {   // its message is "bad file"
        throw LocatedInputError(located(origin.file, 0, "key '" + std::string(key) + "': " + kYamlNestedTooDeep));
    } catch (const YAML::Exception& e) {
        throw LocatedInputError(located(origin.file, 0, "key '" + std::string(key) + "': cannot parse '" + value + "': " + e.msg));
    }
    try {
        reject_alias_cycles(parsed, origin.file);
    } catch (const InputError& e) {
        // The reason without its "<command line>:N: " (a line of the value, not of a file).
        std::string why = e.what();
        if (const std::size_t at = why.find(": "); at != std::string::npos) why = why.substr(at + 2);
        throw LocatedInputError(located(origin.file, 0, "key '" + std::string(key) + "': '" + value + "': " + why));
    }
    // Build {a: {b: {c: value}}} and merge it like an including file would.
    std::vector<std::string> parts;
    try {
        parts = split_key(key);
    } catch (const InputError& e) {
        throw LocatedInputError(located(origin.file, 0, e.what()));
    }
    Node overlay = convert(parsed, origin, std::string(key));
    for (auto it = parts.rbegin(); it != parts.rend(); ++it) {
        Node parent;
        parent.origin = origin;
        parent.keys.push_back(*it);
        parent.children.push_back(std::move(overlay));
        overlay = std::move(parent);
    }
    merge(*root_, overlay, "");
}

void Config::set_assignment(std::string_view assignment) {
    const std::size_t eq = assignment.find('=');
    if (eq == std::string_view::npos || eq == 0)
        throw LocatedInputError(located(kCommandLineOrigin, 0,
                                 "expected key=value, got '" + std::string(assignment) + "'"));
    set(assignment.substr(0, eq), std::string(assignment.substr(eq + 1)));
}

std::vector<std::string> Config::unused_keys() const {
    std::vector<const Node*> nodes;
    std::vector<std::string> keys;
    collect_unused(*root_, "", nodes, keys);
    return keys;
}

void Config::check_all_used() const {
    std::vector<const Node*> nodes;
    std::vector<std::string> keys;
    collect_unused(*root_, "", nodes, keys);
    if (nodes.empty()) return;
    std::vector<std::string> known;
    collect_used(*root_, "", known);
    for (const auto& [key, value] : defaults_used_) known.push_back(key);
    for (const std::string& key : asked_)
        if (std::find(known.begin(), known.end(), key) == known.end()) known.push_back(key);
    const std::vector<std::string> meant = likely_meant(keys.front(), known);
    std::string hint = "misspelled?";
    if (meant.size() == 1) hint = "did you mean '" + meant.front() + "'?";
    else if (!meant.empty()) {
        hint = "did you mean one of";
        for (std::size_t i = 0; i < meant.size() && i < 3; ++i) hint += (i ? ", '" : " '") + meant[i] + "'";
        hint += meant.size() > 3 ? ", ... (" + std::to_string(meant.size()) + " keys end so)?" : "?";
    }
    std::string msg = "unknown key '" + keys.front() + "' (not read by the model; " + hint + ")";
    if (keys.size() > 1) msg += " and " + std::to_string(keys.size() - 1) + " more";
    throw LocatedInputError(located(nodes.front()->origin.file, nodes.front()->origin.line, msg));
}

std::string Config::resolved_yaml(DumpOrigins origins) const {
    YAML::Emitter out;
    emit(out, *root_, false, origins == DumpOrigins::yes);
    std::string text = std::string(out.c_str()) + "\n";
    if (origins == DumpOrigins::yes) text = std::string(kResolvedHeader) + design_file() + "\n" + text;
    if (origins == DumpOrigins::yes && !defaults_used_.empty()) {
        text += "# Defaults the model used for keys that no file or --set gives:\n";
        for (const auto& [key, value] : defaults_used_) text += "#   " + key + ": " + value + "\n";
    }
    return text;
}

std::string Config::canonical_yaml() const {
    YAML::Emitter out;
    emit(out, *root_, true, false);
    return std::string(out.c_str()) + "\n";
}

std::uint64_t Config::hash() const { return fnv1a64(canonical_yaml()); }

std::string Config::hash_hex() const { return hex16(hash()); }

// The supported types (docs/configuration.md).
#define PLENSIM_CONFIG_SCALAR(T)                                                        \
    template T Config::get<T>(std::string_view) const;                                  \
    template T Config::get_or<T>(std::string_view, T) const;
#define PLENSIM_CONFIG_NUMBER(T)                                                        \
    PLENSIM_CONFIG_SCALAR(T)                                                            \
    template T Config::get<T>(std::string_view, const Range<T>&) const;                 \
    template T Config::get_or<T>(std::string_view, T, const Range<T>&) const;
PLENSIM_CONFIG_NUMBER(int)
PLENSIM_CONFIG_NUMBER(long)
PLENSIM_CONFIG_NUMBER(long long)
PLENSIM_CONFIG_NUMBER(unsigned)
PLENSIM_CONFIG_NUMBER(unsigned long)
PLENSIM_CONFIG_NUMBER(unsigned long long)
PLENSIM_CONFIG_NUMBER(double)
PLENSIM_CONFIG_SCALAR(bool)
PLENSIM_CONFIG_SCALAR(std::string)
PLENSIM_CONFIG_SCALAR(std::vector<int>)
PLENSIM_CONFIG_SCALAR(std::vector<long>)
PLENSIM_CONFIG_SCALAR(std::vector<long long>)
PLENSIM_CONFIG_SCALAR(std::vector<double>)
PLENSIM_CONFIG_SCALAR(std::vector<std::string>)
#undef PLENSIM_CONFIG_NUMBER
#undef PLENSIM_CONFIG_SCALAR

}  // namespace plensim::config
