#include "kernels/yaml_file.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <unordered_map>
#include <utility>
#include <vector>

#include <yaml-cpp/depthguard.h>

#include "kernels/errors.h"
#include "kernels/image_io.h"

namespace plensim {
namespace {

int line_of(const YAML::Node& node) { return node.Mark().line >= 0 ? node.Mark().line + 1 : 0; }

void reject_duplicate_keys(const YAML::Node& node, const std::string& path) {
    if (node.IsSequence())
        for (const YAML::Node& item : node) reject_duplicate_keys(item, path);
    if (!node.IsMap()) return;
    std::map<std::string, int> first_line;
    for (const auto& kv : node) {
        if (kv.first.IsScalar()) {
            const auto [it, fresh] = first_line.emplace(kv.first.Scalar(), line_of(kv.first));
            if (!fresh)
                throw InputError(located(path, line_of(kv.first), "duplicate key '" + kv.first.Scalar() + "' (first at line " +
                                                                      std::to_string(it->second) + ")"));
        }
        reject_duplicate_keys(kv.second, path);
    }
}

// The closing quote of the quoted scalar whose opening quote is text[open]: a '"' not escaped by
// a backslash, or a '\'' not doubled. npos when the text ends first.
std::size_t closing_quote(const std::string& text, std::size_t open) {
    const char quote = text[open];
    for (std::size_t i = open + 1; i < text.size(); ++i) {
        if (quote == '"' && text[i] == '\\') { ++i; continue; }
        if (text[i] != quote) continue;
        if (quote == '\'' && i + 1 < text.size() && text[i + 1] == '\'') { ++i; continue; }
        return i;
    }
    return std::string::npos;
}

// yaml-cpp takes a quoted scalar that the text ends inside as ending there, so `name: "abc` in a
// file swallows every line after it (their keys never read, their values never checked).
void reject_open_quote(const YAML::Node& scalar, const std::string& text, const std::string& file) {
    const auto pos = static_cast<std::size_t>(std::max(0, scalar.Mark().pos));
    if (pos < text.size() && (text[pos] == '"' || text[pos] == '\'') && closing_quote(text, pos) == std::string::npos)
        throw InputError(located(file, scalar.Mark().line + 1,
                                 std::string("a quoted value whose closing ") + (text[pos] == '"' ? "\"" : "'") +
                                     " is missing (it would run to the end of the file)"));
}

// More values than any input of the model holds (a design, a scene, a camera or a table has a
// few thousand): counted as the readers would meet them, every use of an alias anew, so that an
// alias-of-aliases document ("billion laughs") is refused before a reader walks it for hours.
constexpr std::uint64_t kMaxExpandedValues = 1'000'000;

// The collections walked already, by the position their text starts at (a node that aliases
// share is one node: one position), each with its expanded value count.
struct WalkedNodes {
    std::unordered_map<int, std::vector<std::pair<YAML::Node, std::uint64_t>>> by_position;
    const std::uint64_t* find(const YAML::Node& node) const {
        const auto it = by_position.find(node.Mark().pos);
        if (it == by_position.end()) return nullptr;
        for (const auto& [seen, count] : it->second)
            if (seen.is(node)) return &count;
        return nullptr;
    }
};

// Depth-first over the collections; `path` holds the collections from the root to `node`, `done`
// those fully walked (a node an alias shares is walked once). With the document's `text`, each
// scalar is checked for a quote the text ends inside as well. Returns the values `node` expands to.
std::uint64_t walk_for_cycles(const YAML::Node& node, const std::string& file, const std::string* text, std::vector<YAML::Node>& path,
                              WalkedNodes& done) {
    if (node.IsScalar() && text) reject_open_quote(node, *text, file);
    if (!node.IsMap() && !node.IsSequence()) return 1;
    for (const YAML::Node& above : path)
        if (above.is(node))
            throw InputError(located(file, line_of(node), "a YAML alias stands inside the node its anchor names (a document without end)"));
    if (const std::uint64_t* count = done.find(node)) return *count;
    path.push_back(node);
    std::uint64_t count = 1;
    const auto add = [&](std::uint64_t values) {
        count += values;
        if (count > kMaxExpandedValues)
            throw InputError(located(file, line_of(node), "the document holds more than " + std::to_string(kMaxExpandedValues) +
                                                              " values, counting each use of an alias (*name) anew; an input of "
                                                              "the model holds a few thousand"));
    };
    if (node.IsMap())
        for (const auto& kv : node) {
            add(walk_for_cycles(kv.first, file, text, path, done));
            add(walk_for_cycles(kv.second, file, text, path, done));
        }
    else
        for (const YAML::Node& item : node) add(walk_for_cycles(item, file, text, path, done));
    path.pop_back();
    done.by_position[node.Mark().pos].emplace_back(node, count);
    return count;
}

}  // namespace

void reject_alias_cycles(const YAML::Node& root, const std::string& file) {
    std::vector<YAML::Node> path;
    WalkedNodes done;
    walk_for_cycles(root, file, nullptr, path, done);
}

std::optional<TextFault> find_non_yaml_text(const std::string& text) {
    int line = 1;
    auto code_of = [](unsigned char c) {
        char code[8];
        std::snprintf(code, sizeof code, "0x%02X", c);
        return std::string(code);
    };
    for (std::size_t i = 0; i < text.size();) {
        const auto c = static_cast<unsigned char>(text[i]);
        if (c == '\n') ++line;
        if (c < 0x80) {
            if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7F)
                return TextFault{line, "control character " + code_of(c) +
                                           " in the text (YAML holds printable characters, tabs and line ends)"};
            ++i;
            continue;
        }
        // UTF-8: a lead byte of 2, 3 or 4 bytes, then continuation bytes 10xxxxxx; no overlong
        // form, no surrogate, nothing above U+10FFFF (RFC 3629).
        const int length = c >= 0xC2 && c <= 0xDF ? 2 : c >= 0xE0 && c <= 0xEF ? 3 : c >= 0xF0 && c <= 0xF4 ? 4 : 0;
        bool ok = length != 0 && i + static_cast<std::size_t>(length) <= text.size();
        for (int k = 1; ok && k < length; ++k) ok = (static_cast<unsigned char>(text[i + k]) & 0xC0) == 0x80;
        if (ok && length >= 3) {
            const auto second = static_cast<unsigned char>(text[i + 1]);
            ok = !(c == 0xE0 && second < 0xA0) && !(c == 0xED && second > 0x9F) && !(c == 0xF0 && second < 0x90) &&
                 !(c == 0xF4 && second > 0x8F);
        }
        if (!ok) return TextFault{line, "byte " + code_of(c) + " is not UTF-8 (YAML text is UTF-8)"};
        // The C1 controls U+0080..U+009F but NEL (U+0085) are no printable YAML characters either.
        if (const auto second = static_cast<unsigned char>(text[i + 1]); c == 0xC2 && second <= 0x9F && second != 0x85) {
            char code[12];
            std::snprintf(code, sizeof code, "U+%04X", static_cast<unsigned>(second));
            return TextFault{line, std::string("control character ") + code +
                                       " in the text (YAML holds printable characters, tabs and line ends)"};
        }
        i += static_cast<std::size_t>(length);
    }
    return std::nullopt;
}

void reject_non_yaml_text(const std::string& text, const std::string& file) {
    if (const std::optional<TextFault> fault = find_non_yaml_text(text)) throw InputError(located(file, fault->line, fault->what));
}

std::string yaml_syntax_hint(const std::string& text, int line) {
    std::size_t start = 0;
    for (int l = 1; l < line && start != std::string::npos; ++l) {
        start = text.find('\n', start);
        if (start != std::string::npos) ++start;
    }
    if (start == std::string::npos) return {};
    const std::size_t first = text.find_first_not_of(" \t", start);
    const std::string indent = text.substr(start, (first == std::string::npos ? text.size() : first) - start);
    return indent.find('\t') != std::string::npos ? " (a tab indents line " + std::to_string(line) + ": YAML indents with spaces)"
                                                   : std::string();
}

YAML::Node load_yaml_document(const std::string& text, const std::string& file, const std::string& what) {
    reject_non_yaml_text(text, file);
    std::vector<YAML::Node> docs;
    try {
        docs = YAML::LoadAll(text);   // yaml-cpp's Load would keep the first document and drop the rest
    } catch (const YAML::DeepRecursion& e) {   // its message ("bad file") says nothing of the cause
        throw InputError(located(file, e.mark.line + 1, std::string("YAML syntax error: ") + kYamlNestedTooDeep));
    } catch (const YAML::Exception& e) {
        throw InputError(located(file, e.mark.line + 1, "YAML syntax error: " + e.msg + yaml_syntax_hint(text, e.mark.line + 1)));
    }
    if (docs.size() > 1)
        throw InputError(located(file, line_of(docs[1]), "a second YAML document ('---'): a " + what + " holds one"));
    const YAML::Node root = docs.empty() ? YAML::Node() : docs.front();
    std::vector<YAML::Node> path;
    WalkedNodes done;
    walk_for_cycles(root, file, &text, path, done);   // alias cycles, open quotes, expanded size; each node once
    return root;
}

YAML::Node load_yaml_text(const std::string& text, const std::string& file, const std::string& what) {
    const YAML::Node root = load_yaml_document(text, file, what);
    reject_duplicate_keys(root, file);
    return root;
}

std::string read_yaml_input(const std::string& path, const std::string& what) { return read_text_input(path, what); }

YAML::Node load_yaml_file(const std::string& path, const std::string& what) {
    return load_yaml_text(read_yaml_input(path, what), path, what);
}

int yaml_line(const YAML::Node& node, std::string_view text) {
    const YAML::Mark mark = node.Mark();
    if (mark.line < 0) return 0;
    if (!node.IsNull() || mark.pos < 0) return mark.line + 1;
    // Back from the token after the null, line by line, to the first line with text before it
    // other than a comment: the key or dash the null belongs to (`key: ~` has its `~` there).
    std::size_t end = std::min(static_cast<std::size_t>(mark.pos), text.size());
    for (int line = mark.line; line >= 0; --line) {
        const std::size_t newline = end == 0 ? std::string_view::npos : text.rfind('\n', end - 1);
        const std::size_t start = newline == std::string_view::npos ? 0 : newline + 1;
        std::string_view content = text.substr(start, end - start);
        for (std::size_t hash = content.find('#'); hash != std::string_view::npos; hash = content.find('#', hash + 1))
            if (hash == 0 || content[hash - 1] == ' ' || content[hash - 1] == '\t') {
                content = content.substr(0, hash);
                break;
            }
        if (content.find_first_not_of(" \t\r") != std::string_view::npos) return line + 1;
        if (start == 0) break;
        end = start - 1;
    }
    return mark.line + 1;
}

}  // namespace plensim
