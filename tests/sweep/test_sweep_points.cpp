// Points computed from their index (apps/sweep/points.h): the same points, ids and errors as
// expand(), for sweeps too large to list, and shards up to the point limit.
#include <catch2/catch.hpp>

#include <string>

#include "apps/sweep/points.h"
#include "apps/sweep/spec.h"
#include "kernels/errors.h"

using namespace plensim;
using namespace plensim::sweep;

namespace {

std::string error_of(const SweepSpec& spec) {
    try {
        (void)PointSpace(spec);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST_CASE("sweep points: a cartesian sweep's points by index are expand's, in its order", "[sweep]") {
    const SweepSpec s = parse_sweep_text("base: d.yaml\naxes:\n  a.x: [1, 2]\n  b.y: [p, q, r]\n  c.z: [[0], [0, 3]]\n", "s.yaml");
    const std::vector<Point> listed = expand(s);
    const PointSpace points(s);
    REQUIRE(points.size() == listed.size());
    for (std::size_t i = 0; i < listed.size(); ++i) {
        CHECK(points.at(i).index == i);
        CHECK(points.at(i).assignments == listed[i].assignments);
        CHECK(points.at(i).id == listed[i].id);
        CHECK(points.is_point(i, listed[i].id));
    }
    CHECK_FALSE(points.is_point(listed.size(), listed[0].id));
    CHECK(points.index_of(listed[7].id) == 7u);
}

TEST_CASE("sweep points: a zip sweep's points by index are expand's", "[sweep]") {
    const SweepSpec s = parse_sweep_text("base: d.yaml\nmode: zip\naxes:\n  a.x: [1, 2, 3]\n  b.y: [4, 5, 6]\n", "s.yaml");
    const std::vector<Point> listed = expand(s);
    const PointSpace points(s);
    REQUIRE(points.size() == 3);
    for (std::size_t i = 0; i < listed.size(); ++i) CHECK(points.at(i).id == listed[i].id);
}

TEST_CASE("sweep points: the first point of each value of an axis", "[sweep]") {
    const SweepSpec s = parse_sweep_text("axes:\n  a.x: [1, 2]\n  base: [d.yaml, e.yaml, f.yaml]\n  c.z: [5, 6]\n", "s.yaml");
    const PointSpace points(s);
    CHECK(points.first_index_with(1, 2) == 4u);
    CHECK(points.at(4).assignments[1].second == "f.yaml");
    CHECK(points.first_index_with(0, 1) == 6u);
}

TEST_CASE("sweep points: a value listed twice names the same points as expand", "[sweep]") {
    for (const char* axes : {"  a.b: [1, 2, 1]\n", "  a.b: [1, 2]\n  c.d: [x, y, x]\n", "  a.b: [1, 2, 1]\n  c.d: [x, y, x]\n",
                             "  a.b: [1, 2, 3, 2]\n  c.d: [x, x]\n"}) {
        const SweepSpec spec = parse_sweep_text(std::string("base: d.yaml\naxes:\n") + axes, "dup.yaml");
        std::string expected;
        try {
            (void)expand(spec);
        } catch (const InputError& e) {
            expected = e.what();
        }
        INFO(axes);
        REQUIRE_FALSE(expected.empty());
        CHECK(error_of(spec) == expected);
    }
}

TEST_CASE("sweep points: a sweep just under 10^7 points is not listed to give one of its points", "[sweep]") {
    // 64 x 256 x 600 points: listing them took 6 GB and two minutes
    const SweepSpec s = parse_sweep_text("base: d.yaml\naxes:\n  a.x: {from: 1, to: 64, step: 1}\n"
                                         "  b.y: {from: 1, to: 256, step: 1}\n  c.z: {from: 1, to: 600, step: 1}\n",
                                         "big.yaml");
    const PointSpace points(s);
    REQUIRE(points.size() == 64u * 256u * 600u);
    const Point last = points.at(points.size() - 1);
    CHECK(last.assignments == std::vector<std::pair<std::string, std::string>>{{"a.x", "64"}, {"b.y", "256"}, {"c.z", "600"}});
    CHECK(last.id == point_id(last.assignments));
}

TEST_CASE("sweep points: more than 10^7 points is an error naming the sweep file's first axis", "[sweep]") {
    const SweepSpec s = parse_sweep_text("base: d.yaml\naxes:\n  a.x: {from: 1, to: 100, step: 1}\n"
                                         "  b.y: {from: 1, to: 1000, step: 1}\n  c.z: {from: 1, to: 101, step: 1}\n",
                                         "big.yaml");
    CHECK(error_of(s) == "big.yaml:3: more than 10^7 points; split the sweep");
}

TEST_CASE("sweep points: a shard count up to the point limit is taken, above it refused", "[sweep]") {
    CHECK(parse_shard_of_points("0/2000000") == std::pair<int, int>{0, 2000000});
    CHECK(parse_shard_of_points("9999999/10000000") == std::pair<int, int>{9999999, 10000000});
    CHECK_THROWS_WITH(parse_shard_of_points("0/10000001"),
                      "--shard: expected K/N with 0 <= K < N <= 10000000 (the most points a sweep has), got '0/10000001'");
    CHECK_THROWS_AS(parse_shard_of_points("2/2"), InputError);
    CHECK_THROWS_AS(parse_shard_of_points("x"), InputError);
}

TEST_CASE("sweep points: a shard's point count", "[sweep]") {
    CHECK(points_in_shard(10, {0, 3}) == 4u);
    CHECK(points_in_shard(10, {2, 3}) == 3u);
    CHECK(points_in_shard(2, {5, 10}) == 0u);
    CHECK(points_in_shard(64u * 256u * 600u, {0, 100000}) == 99u);
}

TEST_CASE("sweep points: zipped axes of unequal lengths (a sweep.json edited by hand) are an input error", "[sweep]") {
    SweepSpec s = parse_sweep_text("base: d.yaml\nmode: zip\naxes:\n  a.x: [1, 2, 3]\n  b.y: [4, 5, 6]\n", "s.yaml");
    s.axes[1].values.pop_back();   // what merge would rebuild from a sweep.json whose second axis lost a value
    CHECK(error_of(s) == "s.yaml:5: zip axis 'b.y' has 2 values, the first axis 3: zipped axes need one value each per point");
}
