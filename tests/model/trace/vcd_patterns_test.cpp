// check_vcd_patterns: a --vcd-signals pattern is refused when fnmatch(3) could not read it as meant
// (an empty one, a '[' that no ']' closes), and accepted whenever glibc reads its sets as sets.
#include <catch2/catch.hpp>

#include <fnmatch.h>

#include <string>

#include "kernels/errors.h"
#include "model/trace/vcd_sink.h"

using plensim::InputError;
using plensim::trace::check_vcd_patterns;

TEST_CASE("A --vcd-signals set that glibc closes is accepted, and matches as glibc reads it", "[vcd][patterns]") {
    // '[[]' is the set {'['}; in '*.[b[]usy' the set is {b, [}; ']' first in a set is a member
    for (const char* p : {"plen.*", "[[]", "*.[b[]usy", "[]]", "[!]]", "*.[[:alpha:]]usy", "plen.\\[x"})
        CHECK_NOTHROW(check_vcd_patterns({p}));
    CHECK(::fnmatch("*.[b[]usy", "plen.census.busy", 0) == 0);
    CHECK(::fnmatch("*.[[:alpha:]]usy", "plen.census.busy", 0) == 0);
}

TEST_CASE("A --vcd-signals '[' that no ']' closes is refused: glibc would match it as the character itself", "[vcd][patterns]") {
    // '[\]' escapes its only ']'; '[[:alpha:]' ends with the class; '[!]' has ']' as its first member
    for (const char* p : {"plen.[", "[\\]", "[a\\]", "[[:alpha:]", "[!]"}) CHECK_THROWS_AS(check_vcd_patterns({p}), InputError);
    CHECK(::fnmatch("plen.[", "plen.[", 0) == 0);   // glibc: the unclosed '[' is the character itself
    CHECK(::fnmatch("[a\\]", "a", 0) == FNM_NOMATCH);   // no set {a, ]}: it matches no signal name
}

TEST_CASE("An empty --vcd-signals pattern is refused", "[vcd][patterns]") {
    CHECK_THROWS_WITH(check_vcd_patterns({"plen.*", ""}),
                      "--vcd-signals: an empty pattern (two commas in a row, one at an end, or only blanks); give "
                      "comma-separated patterns such as 'plen.*,*.busy'");
}
