// Lines of YAML nodes for messages (kernels/yaml_file.h): yaml-cpp marks an empty value at the
// token after it, which can be lines later or past the end of the file.
#include <catch2/catch.hpp>

#include <string>

#include "kernels/yaml_file.h"

using namespace plensim;

namespace {

int line_of_item(const std::string& text, const char* list, std::size_t index) {
    const YAML::Node root = load_yaml_text(text, "t.yaml", "test file");
    return yaml_line(root[list][index], text);
}

}  // namespace

TEST_CASE("yaml_line gives a value its own line", "[yaml]") {
    const std::string text = "a: 1\nlist:\n  - x\n  - {k: 2}\n";
    const YAML::Node root = load_yaml_text(text, "t.yaml", "test file");
    CHECK(yaml_line(root["a"], text) == 1);
    CHECK(yaml_line(root["list"][1], text) == 4);
}

TEST_CASE("yaml_line puts an empty list item on its dash's line, not the next item's", "[yaml]") {
    // yaml-cpp marks the null of line 3 at line 4's dash.
    CHECK(line_of_item("list:\n  - x\n  -\n  - y\n", "list", 1) == 3);
}

TEST_CASE("yaml_line skips the comments and blank lines between an empty item and the next token", "[yaml]") {
    // The dash is on line 2 (with a comment); lines 3 and 4 are blank and a comment.
    CHECK(line_of_item("list:\n  -   # nothing yet\n\n  # the next one\n  - y\n", "list", 0) == 2);
}

TEST_CASE("yaml_line puts an empty last item on its line, inside the file", "[yaml]") {
    // The null is marked after the last line end (line 4 of a 3-line file).
    CHECK(line_of_item("list:\n  - x\n  -\n", "list", 1) == 3);
}

TEST_CASE("yaml_line puts an empty value on its key's line, and an explicit null on its own", "[yaml]") {
    const std::string text = "a:\n\nb: ~\nc:\n";
    const YAML::Node root = load_yaml_text(text, "t.yaml", "test file");
    CHECK(yaml_line(root["a"], text) == 1);   // marked at line 3's b
    CHECK(yaml_line(root["b"], text) == 3);
    CHECK(yaml_line(root["c"], text) == 4);   // marked past the end
}

TEST_CASE("yaml_line reads a file with Windows line ends", "[yaml]") {
    CHECK(line_of_item("list:\r\n  - x\r\n  -\r\n  - y\r\n", "list", 1) == 3);
}
