#pragma once
// Reading a small YAML input file (a scene, camera constants) strictly: yaml-cpp alone would keep
// the first of two equal keys' values silently, and the first of several documents.
#include <string>

#include <yaml-cpp/yaml.h>

namespace plensim {

// The file's one document. InputError naming the file (and line): missing or a directory, YAML
// syntax, a second document ('---'), a key given twice in one mapping.
YAML::Node load_yaml_file(const std::string& path, const std::string& what);

// InputError "file:line: ..." when an alias (*a) stands inside the node its anchor (&a) names: the
// document would never end, and walking it would recurse until the stack overflows.
void reject_alias_cycles(const YAML::Node& root, const std::string& file);

}  // namespace plensim
