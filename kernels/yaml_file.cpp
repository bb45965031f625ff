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

}  // namespace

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
    reject_duplicate_keys(root, path);
    return root;
}

}  // namespace plensim
