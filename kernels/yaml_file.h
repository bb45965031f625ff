#pragma once
// Reading a small YAML input file (a scene, camera constants) strictly: yaml-cpp alone would keep
// the first of two equal keys' values silently, and the first of several documents.
#include <optional>
#include <string>
#include <string_view>

#include <yaml-cpp/yaml.h>

namespace plensim {

// What a YAML::DeepRecursion means (its own message is "bad file").
inline constexpr const char* kYamlNestedTooDeep = "collections nested deeper than the reader takes (about 500 levels)";

// The file's one document. InputError naming the file (and line): missing or a directory, YAML
// syntax, a second document ('---'), a key given twice in one mapping, text that is not UTF-8.
YAML::Node load_yaml_file(const std::string& path, const std::string& what);
// The text of a YAML input file (InputError when it is missing, a directory or unreadable), for
// load_yaml_text and yaml_line.
std::string read_yaml_input(const std::string& path, const std::string& what);
// The same for text already read (`file` names it in the messages).
YAML::Node load_yaml_text(const std::string& text, const std::string& file, const std::string& what);
// The checks every YAML input shares, a key given twice aside (a config file finds those in its
// own tree, with the line of the first): text that is not UTF-8, YAML syntax, a second document,
// an alias inside its own anchor, a quoted value the text ends inside. `what` names the file's kind in the second document's message.
YAML::Node load_yaml_document(const std::string& text, const std::string& file, const std::string& what);

// InputError "file:line: ..." for text a YAML file may not hold (YAML 1.2 §5.1): bytes that are not
// UTF-8 (they would reach report.json, which must be) and control characters other than tab, line
// feed and carriage return (a NUL would cut a name short where C strings carry it).
void reject_non_yaml_text(const std::string& text, const std::string& file);
// The first such fault of `text`: its line (1-based) and what it is; nothing if there is none.
struct TextFault {
    int line;
    std::string what;
};
std::optional<TextFault> find_non_yaml_text(const std::string& text);

// What to add to a YAML syntax error at `line` (1-based) of `text`: a hint when a tab indents that
// line (yaml-cpp then says only "illegal map value" or the like), else nothing.
std::string yaml_syntax_hint(const std::string& text, int line);

// The line (1-based) of `node` in the `text` it was loaded from. yaml-cpp marks an empty value
// (`key:` or a `-` with nothing after it) at the next token, often on a later line or past the
// end of the file; such a null is put on the line of the last text before that token, its key's
// or its dash's. 0 for a node without a mark.
int yaml_line(const YAML::Node& node, std::string_view text);

// InputError "file:line: ..." when an alias (*a) stands inside the node its anchor (&a) names: the
// document would never end, and walking it would recurse until the stack overflows.
void reject_alias_cycles(const YAML::Node& root, const std::string& file);

}  // namespace plensim
