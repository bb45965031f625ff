#include "kernels/yaml_file.h"

#include <map>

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

// Depth-first over the collections; `path` holds the collections from the root to `node`, `done`
// those fully walked (a node an alias shares is walked once).
void walk_for_cycles(const YAML::Node& node, const std::string& file, std::vector<YAML::Node>& path,
                     std::vector<YAML::Node>& done) {
    if (!node.IsMap() && !node.IsSequence()) return;
    for (const YAML::Node& above : path)
        if (above.is(node))
            throw InputError(located(file, line_of(node), "a YAML alias stands inside the node its anchor names (a document without end)"));
    for (const YAML::Node& seen : done)
        if (seen.is(node)) return;
    path.push_back(node);
    if (node.IsMap())
        for (const auto& kv : node) {
            walk_for_cycles(kv.first, file, path, done);
            walk_for_cycles(kv.second, file, path, done);
        }
    else
        for (const YAML::Node& item : node) walk_for_cycles(item, file, path, done);
    path.pop_back();
    done.push_back(node);
}

}  // namespace

void reject_alias_cycles(const YAML::Node& root, const std::string& file) {
    std::vector<YAML::Node> path, done;
    walk_for_cycles(root, file, path, done);
}

YAML::Node load_yaml_file(const std::string& path, const std::string& what) {
    require_input_file(path, what);
    std::vector<YAML::Node> docs;
    try {
        docs = YAML::LoadAllFromFile(path);
    } catch (const YAML::BadFile&) {
        throw InputError(located(path, 0, "cannot open " + what));
    } catch (const YAML::Exception& e) {
        throw InputError(located(path, e.mark.line + 1, "malformed YAML: " + e.msg));
    }
    if (docs.size() > 1)
        throw InputError(located(path, line_of(docs[1]), "a second YAML document ('---'): a " + what + " holds one"));
    const YAML::Node root = docs.empty() ? YAML::Node() : docs.front();
    reject_alias_cycles(root, path);
    reject_duplicate_keys(root, path);
    return root;
}

}  // namespace plensim
