// What makes two sweep directories one sweep (apps/sweep/identity.h).
#include <catch2/catch.hpp>

#include "apps/sweep/identity.h"

using namespace plensim::sweep;

namespace {
SweepSpec two_point_spec() {
    return parse_sweep_text("base: d.yaml\naxes:\n  a.b: [1, 2]\nconstraints: ['bram18k <= 100']\n", "s.yaml");
}
const nlohmann::ordered_json kInput = input_identity("", "", "", "none", 0, "r5_default");
}  // namespace

TEST_CASE("sweep identity: the same spec, designs and frame are the same sweep", "[sweep]") {
    CHECK(identity_difference(sweep_identity(two_point_spec(), {"aa", "bb"}, kInput),
                              sweep_identity(two_point_spec(), {"bb", "aa"}, kInput)) == "");   // base order does not matter
}

TEST_CASE("sweep identity: each part that differs is named", "[sweep]") {
    const nlohmann::ordered_json a = sweep_identity(two_point_spec(), {"aa"}, kInput);
    SweepSpec other = two_point_spec();
    other.constraints.clear();
    other.axes.front().values = {"1", "3"};
    const nlohmann::ordered_json b =
        sweep_identity(other, {"ab"}, input_identity("", "", "", "none", 0, "another_scene"));
    CHECK(identity_difference(a, b) ==
          "axes, base designs (a design, a file it includes, or the platform), constraints, "
          "input frame (image, calibration, truth or Bayer pattern)");
}

TEST_CASE("sweep identity: a directory without a recorded identity differs from one with it", "[sweep]") {
    const nlohmann::ordered_json a = sweep_identity(two_point_spec(), {"aa"}, kInput);
    CHECK(identity_difference(nullptr, a) == "recorded description (one has none)");
    CHECK(identity_difference(nullptr, nullptr) == "");   // two directories of builds before identities
}
