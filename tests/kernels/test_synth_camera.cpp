// Synthetic focused-plenoptic camera (kernels/synth_camera.h, kernels/scenes.h).
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>

#include "kernels/calibration.h"
#include "test_support.h"
#include "kernels/errors.h"
#include "kernels/image_io.h"
#include "kernels/lattice.h"
#include "kernels/scenes.h"
#include "kernels/synth_camera.h"

using namespace plensim;
namespace fs = std::filesystem;

namespace {

// A fresh directory per test, removed at the end.
struct TempDir {
    fs::path path;
    explicit TempDir(const std::string& tag)
        : path(fs::temp_directory_path() / ("plensim_synth_" + std::to_string(::getpid()) + "_" + tag)) {
        fs::remove_all(path);
        fs::create_directories(path);
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
    [[nodiscard]] std::string file(const std::string& name, const std::string& text) const {
        const fs::path p = path / name;
        std::ofstream(p) << text;
        return p.string();
    }
};

// The small scene's camera with nothing that perturbs intensities: no noise, blur or vignetting.
SceneDescription clean_scene(std::vector<SceneSurface> surfaces) {
    SceneDescription s = builtin_scene("small");
    s.surfaces = std::move(surfaces);
    s.noise_sigma_dn = 0.0;
    s.blur_gain_px = 0.0;
    s.vignetting = 0.0;
    return s;
}

SceneSurface plane(double v, SurfaceBounds bounds = {}) {
    SceneSurface s;
    s.name = "plane_" + std::to_string(v);
    s.kind = SurfaceKind::plane;
    s.virtual_depth = v;
    s.bounds = bounds;
    s.texture.scale_px = 5.0 * v;
    return s;
}

SceneSurface uniform_plane(double v, double mean) {
    SceneSurface s = plane(v);
    s.texture.mean = mean;
    s.texture.contrast = 0.0;
    return s;
}

struct PixelLens {
    LatticeCoord lattice;
    Vec2 centre_px;
    double r_px;
};

PixelLens lens_of(const LensLattice& lattice, int x, int y) {
    const Vec2 p{static_cast<double>(x), static_cast<double>(y)};
    const LatticeCoord l = lattice.nearest_lens(p);
    const Vec2 c = lattice.centre_px(l);
    return {l, c, (p - c).norm()};
}

LensLattice lattice_of(const SceneDescription& s) { return LensLattice(s.calibration, s.width_px, s.height_px); }

}  // namespace

TEST_CASE("render_scene is bit-identical from run to run", "[synth]") {
    const SceneDescription scene = builtin_scene("small");
    const RenderedScene a = render_scene(scene);
    const RenderedScene b = render_scene(scene);
    REQUIRE(a.raw.width == 160);
    REQUIRE(a.raw.height == 128);
    CHECK(a.raw == b.raw);
    CHECK(a.truth == b.truth);
}

TEST_CASE("render_peak_bytes counts the raw image, the truth and the signal plane per pixel", "[synth]") {
    SceneDescription scene = builtin_scene("small");
    scene.width_px = 1000;
    scene.height_px = 500;
    // 500 000 px x (1 B raw + 4 B float truth + 8 B double signal) = 6 500 000 B
    CHECK(render_peak_bytes(scene) == 6'500'000u);
}

TEST_CASE("a different scene seed changes texture and noise", "[synth]") {
    SceneDescription scene = builtin_scene("small");
    const RenderedScene a = render_scene(scene);
    scene.seed += 1;
    const RenderedScene b = render_scene(scene);
    CHECK_FALSE(a.raw == b.raw);
    CHECK(a.truth == b.truth);   // the geometry does not depend on the seed
}

TEST_CASE("pixels outside their micro-lens disc are dark", "[synth]") {
    SceneDescription scene = builtin_scene("small");
    scene.noise_sigma_dn = 0.0;
    const RenderedScene r = render_scene(scene);
    const LensLattice lattice = lattice_of(scene);
    const double lens_radius_px = scene.calibration.diameter_px / 2.0;
    std::size_t gap = 0, bright_inside = 0, inside = 0;
    for (int y = 0; y < r.raw.height; ++y)
        for (int x = 0; x < r.raw.width; ++x) {
            if (lens_of(lattice, x, y).r_px > lens_radius_px) {
                ++gap;
                REQUIRE(r.raw.at(x, y) == 0);
            } else {
                ++inside;
                bright_inside += r.raw.at(x, y) > 20;
            }
        }
    // Hexagonal cell minus inscribed disc: 1 - pi / (2 sqrt 3) = 0.0931 of the sensor is gap.
    CHECK(static_cast<double>(gap) / r.raw.size() == Approx(1.0 - std::numbers::pi / (2.0 * std::sqrt(3.0))).margin(0.01));
    CHECK(bright_inside > inside * 9 / 10);
}

TEST_CASE("a fronto-parallel plane's truth is its v on Eq. 12 valid pixels and 0 elsewhere", "[synth]") {
    const SceneDescription scene = clean_scene({plane(3.0)});
    const RenderedScene r = render_scene(scene);
    const LensLattice lattice = lattice_of(scene);
    // small: d_L = 17.3, b_mu = 1 -> valid radius |8.65 - 1| = 7.65 px.
    const double valid_radius_px = 7.65;
    for (int y = 0; y < r.truth.height; ++y)
        for (int x = 0; x < r.truth.width; ++x) {
            const double rp = lens_of(lattice, x, y).r_px;
            if (std::abs(rp - valid_radius_px) < 1e-9) continue;   // exactly on the border: either is right
            REQUIRE(r.truth.at(x, y) == (rp <= valid_radius_px ? 3.0f : 0.0f));
        }
}

TEST_CASE("the truth mask equals the lattice code's Eq. 12 valid mask", "[synth]") {
    SceneDescription scene = builtin_scene("rotated_noninteger");
    scene.supersampling = 1;
    const RenderedScene r = render_scene(scene);
    const LensLattice lattice = lattice_of(scene);
    const MlaGeometry g = compute_mla_geometry(lattice, scene.calibration, scene.width_px, scene.height_px);
    // The unbounded background is hit everywhere, so truth > 0 exactly where Eq. 12 holds.
    std::size_t mismatches = 0;
    for (int y = 0; y < r.truth.height; ++y)
        for (int x = 0; x < r.truth.width; ++x) mismatches += (r.truth.at(x, y) > 0.0f) != (g.valid.at(x, y) == 1);
    CHECK(mismatches == 0);
}

TEST_CASE("occlusion: every pixel sees the surface with the largest v, whatever the list order", "[synth]") {
    const Vec2 disc_centre{80.0, 64.0};
    const double disc_radius_px = 30.0;
    SurfaceBounds b;
    b.kind = BoundsKind::disc;
    b.centre_px = disc_centre;
    b.radius_px = disc_radius_px;
    for (const bool front_first : {false, true}) {
        const SceneSurface back = plane(2.0), front = plane(4.0, b);
        const SceneDescription scene = clean_scene(front_first ? std::vector{front, back} : std::vector{back, front});
        const RenderedScene r = render_scene(scene);
        const LensLattice lattice = lattice_of(scene);
        std::size_t seen_front = 0, seen_back = 0;
        for (int y = 0; y < r.truth.height; ++y)
            for (int x = 0; x < r.truth.width; ++x) {
                const float t = r.truth.at(x, y);
                if (t == 0.0f) continue;
                // The front plane is hit at x_v = c + 4 (x_s - c) (Eq. 6); seen iff that lies in its disc.
                const PixelLens l = lens_of(lattice, x, y);
                const Vec2 x_v = l.centre_px + (Vec2{double(x), double(y)} - l.centre_px) * 4.0;
                const double dist = (x_v - disc_centre).norm();
                if (std::abs(dist - disc_radius_px) < 1e-6) continue;
                REQUIRE(t == (dist <= disc_radius_px ? 4.0f : 2.0f));
                (t == 4.0f ? seen_front : seen_back) += 1;
            }
        CHECK(seen_front > 500);
        CHECK(seen_back > 500);
    }
}

TEST_CASE("a texture point shifts by d_L / v between adjacent micro-images", "[synth]") {
    SceneDescription scene = clean_scene({});
    scene.supersampling = 64;
    const LensLattice lattice = lattice_of(scene);
    const LatticeCoord l1 = lattice.nearest_lens({80.0, 64.0});
    const LatticeCoord l2{l1.a + 1, l1.b};   // neighbour along the first lattice axis
    const Vec2 c1 = lattice.centre_px(l1), c2 = lattice.centre_px(l2);
    const double v = 2.5;
    SceneSurface s = plane(v);
    s.texture.kind = TextureKind::dot;
    s.texture.dot_centre_px = (c1 + c2) * 0.5;   // seen by both lenses
    s.texture.dot_radius_px = 4.0;               // 1.6 px in the micro-images
    s.texture.mean = 0.5;
    s.texture.contrast = 1.0;                    // dot 1, plane 0
    scene.surfaces = {s};
    const RenderedScene r = render_scene(scene);

    auto local_centroid = [&](LatticeCoord lens) {
        double sum = 0.0, sx = 0.0, sy = 0.0;
        for (int y = 0; y < r.raw.height; ++y)
            for (int x = 0; x < r.raw.width; ++x) {
                if (!(lattice.nearest_lens({double(x), double(y)}) == lens)) continue;
                const double w = r.raw.at(x, y);
                sum += w;
                sx += w * x;
                sy += w * y;
            }
        REQUIRE(sum > 0.0);
        return Vec2{sx / sum, sy / sum} - lattice.centre_px(lens);
    };
    const Vec2 m1 = local_centroid(l1), m2 = local_centroid(l2);
    // Eq. 6 inverted: x_s - c = (x_v - c) / v, so the local positions differ by (c2 - c1) / v,
    // |c2 - c1| / v = 17.3 / 2.5 = 6.92 px (Eq. 4: disparity d_L / v).
    const Vec2 shift = m1 - m2;
    const Vec2 expected = (c2 - c1) * (1.0 / v);
    CHECK(expected.norm() == Approx(6.92).margin(1e-9));
    CHECK(shift.x == Approx(expected.x).margin(0.1));
    CHECK(shift.y == Approx(expected.y).margin(0.1));
}

TEST_CASE("a slanted plane's truth satisfies v = v0 + g.(x_v - p0) and is linear across lens centres", "[synth]") {
    SceneSurface s = plane(3.0);
    s.kind = SurfaceKind::slanted;
    s.gradient_per_px = {0.004, -0.002};
    s.reference_px = {79.5, 63.5};
    const SceneDescription scene = clean_scene({s});
    const RenderedScene r = render_scene(scene);
    const LensLattice lattice = lattice_of(scene);
    double lo = 1e9, hi = 0.0;
    for (int y = 0; y < r.truth.height; ++y)
        for (int x = 0; x < r.truth.width; ++x) {
            const double t = r.truth.at(x, y);
            if (t == 0.0) continue;
            lo = std::min(lo, t);
            hi = std::max(hi, t);
            const PixelLens l = lens_of(lattice, x, y);
            const Vec2 x_v = l.centre_px + (Vec2{double(x), double(y)} - l.centre_px) * t;   // Eq. 6
            REQUIRE(t == Approx(3.0 + s.gradient_per_px.dot(x_v - s.reference_px)).epsilon(1e-5));
            // At a lens centre x_v = c, so v = v0 + g.(c - p0) exactly; the pixel nearest the centre
            // is at most 0.71 px away: |dv| <= v |g| 0.71 / (1 - |g| 0.71) < 0.02.
            if (l.r_px <= 0.71) CHECK(t == Approx(3.0 + s.gradient_per_px.dot(l.centre_px - s.reference_px)).margin(0.02));
        }
    // Over the image the plane spans about 3 -+ (0.004 * 79.5 + 0.002 * 63.5) = 2.56 .. 3.45.
    CHECK(lo == Approx(2.555).margin(0.08));
    CHECK(hi == Approx(3.445).margin(0.08));
}

TEST_CASE("a non-square image with a rotated lattice and non-integer pitch keeps its lens-type phase", "[synth]") {
    const SceneDescription scene = builtin_scene("rotated_noninteger");
    const RenderedScene r = render_scene(scene);
    REQUIRE(r.raw.width == 640);
    REQUIRE(r.raw.height == 480);
    REQUIRE(r.truth.width == 640);
    // The calibration survives the XML writer and reader, and type 0 sits at lattice point (1, 0).
    const Calibration c = parse_calibration_xml_text(calibration_to_xml_text(r.calibration), "synth");
    const LensLattice lattice(c, 640, 480);
    CHECK(c.diameter_px == Approx(34.86));
    CHECK(c.rotation_rad == Approx(0.13));
    CHECK(lattice.type_of({1, 0}) == 0);
    CHECK(lattice.type_of({2, 0}) == 1);   // type-1 offset = type 0 + e1
    CHECK(lattice.type_of({0, 0}) == 2);   // type-2 offset = type 0 - e1
    // Valid area per lens: pi (17.43 - 1.5)^2 / (sqrt(3)/2 * 34.86^2) = 797.2 / 1052.4 = 0.7575.
    const auto valid = std::count_if(r.truth.data.begin(), r.truth.data.end(), [](float t) { return t > 0.0f; });
    CHECK(static_cast<double>(valid) / r.truth.size() == Approx(0.7575).margin(0.01));
    // Gaps stay dark under sensor noise (sigma 1 DN: 6 sigma).
    for (int y = 0; y < 480; ++y)
        for (int x = 0; x < 640; ++x)
            if (lens_of(lattice, x, y).r_px > c.diameter_px / 2.0) REQUIRE(r.raw.at(x, y) <= 6);
}

TEST_CASE("defocus blur is smallest for the lens type focused at the plane's depth", "[synth]") {
    SceneDescription scene = clean_scene({plane(2.1)});
    scene.blur_gain_px = 6.0;   // blur radius: type 0 (focus 2.1) 0 px, type 1 (3.4) 1.09 px, type 2 (5.75) 1.81 px
    scene.supersampling = 32;
    REQUIRE(scene.focus_virtual_depth[0] == Approx(2.1));
    const RenderedScene r = render_scene(scene);
    const LensLattice lattice = lattice_of(scene);
    std::array<double, 3> energy{}, count{};
    for (int y = 0; y < r.raw.height; ++y)
        for (int x = 0; x + 1 < r.raw.width; ++x) {
            const PixelLens a = lens_of(lattice, x, y), b = lens_of(lattice, x + 1, y);
            if (!(a.lattice == b.lattice) || b.r_px > 6.0 || a.r_px > 6.0) continue;   // away from the rim
            const auto k = static_cast<std::size_t>(lattice.type_of(a.lattice));
            const double d = double(r.raw.at(x + 1, y)) - r.raw.at(x, y);
            energy[k] += d * d;
            count[k] += 1;
        }
    const double sharp0 = energy[0] / count[0], sharp1 = energy[1] / count[1], sharp2 = energy[2] / count[2];
    CHECK(sharp0 > 1.3 * sharp1);
    CHECK(sharp1 > 1.1 * sharp2);
}

TEST_CASE("vignetting falls off as 1 - s (r / r_L)^2 inside each micro-image", "[synth]") {
    SceneDescription scene = clean_scene({uniform_plane(3.0, 0.5)});
    scene.vignetting = 0.4;
    scene.exposure_dn = 200.0;
    scene.supersampling = 1;   // pixel centres only: no rim loss from sub-samples
    const RenderedScene r = render_scene(scene);
    const LensLattice lattice = lattice_of(scene);
    const double lens_radius_px = 8.65;
    // 200 * 0.5 = 100 DN at a centre, 100 * (1 - 0.4) = 60 DN at the rim.
    for (int y = 0; y < r.raw.height; ++y)
        for (int x = 0; x < r.raw.width; ++x) {
            const double rho = lens_of(lattice, x, y).r_px / lens_radius_px;
            if (rho > 1.0) continue;
            REQUIRE(double(r.raw.at(x, y)) == Approx(100.0 * (1.0 - 0.4 * rho * rho)).margin(0.5 + 1e-9));
        }
}

TEST_CASE("sensor noise is zero-mean Gaussian with the requested sigma", "[synth]") {
    SceneDescription scene = clean_scene({uniform_plane(3.0, 0.5)});
    scene.exposure_dn = 200.0;   // 100 DN signal: far from the 0 and 255 clamps
    scene.noise_sigma_dn = 4.0;
    scene.supersampling = 1;
    const RenderedScene r = render_scene(scene);
    const LensLattice lattice = lattice_of(scene);
    double n = 0.0, sum = 0.0, sum2 = 0.0;
    for (int y = 0; y < r.raw.height; ++y)
        for (int x = 0; x < r.raw.width; ++x) {
            if (lens_of(lattice, x, y).r_px > 8.65) continue;
            const double e = r.raw.at(x, y) - 100.0;
            n += 1;
            sum += e;
            sum2 += e * e;
        }
    const double mean = sum / n;
    // ~18,600 samples: standard error of the mean 0.03, of sigma 0.02; rounding adds 1/12 DN^2.
    CHECK(mean == Approx(0.0).margin(0.12));
    CHECK(std::sqrt(sum2 / n - mean * mean) == Approx(std::sqrt(16.0 + 1.0 / 12.0)).margin(0.1));
}

TEST_CASE("every built-in scene renders with its truth in virtual depths 1.5..8", "[synth]") {
    const auto names = builtin_scene_names();
    CHECK(names == std::vector<std::string>{"r5_default", "r5_planes", "rotated_noninteger", "small"});
    for (const std::string& name : names) {
        INFO(name);
        const SceneDescription scene = builtin_scene(name);
        CHECK(scene.name == name);
        const RenderedScene r = render_scene(scene);
        REQUIRE(r.raw.width == scene.width_px);
        REQUIRE(r.raw.height == scene.height_px);
        std::size_t valid = 0;
        for (float t : r.truth.data) {
            if (t == 0.0f) continue;
            ++valid;
            REQUIRE(t >= 1.5f);
            REQUIRE(t <= 8.0f);
        }
        CHECK(valid > r.truth.size() / 2);
    }
}

TEST_CASE("r5_default has the R5 calibration's geometry and lens types", "[synth]") {
    const SceneDescription scene = builtin_scene(kDefaultSceneName);
    CHECK(scene.width_px == 512);
    CHECK(scene.height_px == 512);
    const Calibration& c = scene.calibration;
    CHECK(c.diameter_px == 23.213624954224);
    CHECK(c.rotation_rad == Approx(std::numbers::pi / 2.0));
    CHECK(c.lens_border_px == 1.0);
    const std::array<std::array<double, 2>, 3> ranges{{{1.0, 3.2}, {2.6, 4.2}, {3.5, 100.0}}};
    for (std::size_t k = 0; k < 3; ++k) {
        CHECK(c.lens_types[k].depth_min == ranges[k][0]);
        CHECK(c.lens_types[k].depth_max == ranges[k][1]);
    }
    // Same lens centres and type of every lens as the real R5 calibration file (tests/data holds a copy).
    const Calibration real = read_calibration_xml(test::data_path("r5_tree_Calibration.xml"));
    const LensLattice ours(c, 512, 512), theirs(real, 512, 512);
    for (int a = -15; a <= 15; ++a)
        for (int b = -15; b <= 15; ++b) {
            REQUIRE(ours.type_of({a, b}) == theirs.type_of({a, b}));
            REQUIRE((ours.centre_px({a, b}) - theirs.centre_px({a, b})).norm() < 1e-3);
        }
}

TEST_CASE("r5_default shows its slanted background and all three objects", "[synth]") {
    const RenderedScene r = render_scene(builtin_scene("r5_default"));
    std::size_t box = 0, disc = 0, front = 0, background = 0;
    for (float t : r.truth.data) {
        box += t == 3.6f;
        disc += t == 4.6f;
        front += t == 5.8f;
        background += t >= 1.85f && t <= 3.15f;   // 2.5 -+ (0.0016 + 0.0008) * 256 = 1.89 .. 3.11
    }
    CHECK(box > 5000);
    CHECK(disc > 5000);
    CHECK(front > 5000);
    CHECK(background > 20000);
}

TEST_CASE("an unknown built-in scene name is an error listing the valid names", "[synth]") {
    REQUIRE_THROWS_AS(builtin_scene("nope"), InputError);
    REQUIRE_THROWS_WITH(builtin_scene("nope"), Catch::Contains("'nope'") && Catch::Contains("r5_default") &&
                                                   Catch::Contains("r5_planes") && Catch::Contains("rotated_noninteger") &&
                                                   Catch::Contains("small"));
}

TEST_CASE("a YAML scene with every section parses into the description", "[synth]") {
    const TempDir dir("yaml_full");
    const std::string path = dir.file("scene.yaml", R"(name: demo
width_px: 200
height_px: 150
seed: 99
supersampling: 4
noise_sigma_dn: 2.5
exposure_dn: 180
blur_gain_px: 1.5
vignetting: 0.2
camera:
  diameter_px: 19.5
  rotation_rad: 0.2
  offset_px: [1.5, -2]
  lens_border_px: 1.25
  type0_lattice: [0, 1]
  depth_ranges: [[1, 3], [2.5, 4], [3.5, 20]]
focus_virtual_depth: [2, 3, 5]
surfaces:
  - name: back
    kind: slanted
    virtual_depth: 2.5
    gradient_per_px: [0.001, 0.002]
    reference_px: [100, 75]
  - name: dot
    virtual_depth: 4
    bounds: {kind: disc, centre_px: [50, 60], radius_px: 20}
    texture: {kind: dot, dot_centre_px: [50, 60], dot_radius_px: 5, mean: 0.4, contrast: 0.6}
  - virtual_depth: 6
    bounds: {kind: rectangle, min_px: [120, 20], max_px: [180, 70]}
    texture: {seed: 5, scale_px: 30, octaves: 2}
)");
    const SceneDescription s = read_scene_yaml(path);
    CHECK(s.name == "demo");
    CHECK(s.width_px == 200);
    CHECK(s.height_px == 150);
    CHECK(s.seed == 99);
    CHECK(s.supersampling == 4);
    CHECK(s.noise_sigma_dn == 2.5);
    CHECK(s.exposure_dn == 180.0);
    CHECK(s.blur_gain_px == 1.5);
    CHECK(s.vignetting == 0.2);
    CHECK(s.calibration.diameter_px == 19.5);
    CHECK(s.calibration.lens_border_px == 1.25);
    CHECK(s.calibration.lens_types[2].depth_max == 20.0);
    CHECK(s.focus_virtual_depth == std::array<double, 3>{2.0, 3.0, 5.0});
    CHECK(LensLattice(s.calibration, 200, 150).type_of({0, 1}) == 0);
    REQUIRE(s.surfaces.size() == 3);
    CHECK(s.surfaces[0].kind == SurfaceKind::slanted);
    CHECK(s.surfaces[0].gradient_per_px == Vec2{0.001, 0.002});
    CHECK(s.surfaces[1].bounds.kind == BoundsKind::disc);
    CHECK(s.surfaces[1].texture.kind == TextureKind::dot);
    CHECK(s.surfaces[1].texture.dot_radius_px == 5.0);
    CHECK(s.surfaces[2].name == "surface2");
    CHECK(s.surfaces[2].bounds.max_px == Vec2{180.0, 70.0});
    CHECK(s.surfaces[2].texture.seed == 5);
    CHECK(s.surfaces[2].texture.octaves == 2);
    CHECK(s.surfaces[1].texture.scale_px == 20.0);   // default: 5 * v
    render_scene(s);   // and it renders
}

TEST_CASE("YAML scene errors name the file, the line and the key", "[synth]") {
    const TempDir dir("yaml_errors");
    const std::string head = "width_px: 64\nheight_px: 48\ncamera:\n  diameter_px: 12\n";   // lines 1-4
    struct Case {
        std::string text;
        std::string expected;
    };
    const std::vector<Case> cases{
        {head + "surfaces:\n  - virtual_depth: 2\n    colour: red\n", ":7: key 'surfaces[0].colour': unknown key"},
        {head + "surfaces:\n  - virtual_depth: deep\n", ":6: key 'surfaces[0].virtual_depth': expected a number"},
        {head + "surfaces:\n  - kind: plane\n", ":6: key 'surfaces[0].virtual_depth': missing"},
        {head + "surfaces:\n  - virtual_depth: 2\n    kind: curved\n", ":7: key 'surfaces[0].kind': 'curved' is not one of"},
        {head + "  lens_border_px: 9\nsurfaces:\n  - virtual_depth: 2\n", ":5: key 'camera.lens_border_px': must lie in"},
        {head + "vignetting: 1.5\nsurfaces:\n  - virtual_depth: 2\n", ":5: key 'vignetting': must lie in [0, 1]"},
        {head + "surfaces:\n  - virtual_depth: 2\n    bounds: {kind: disc, centre_px: [1, 2]}\n",
         ":7: key 'surfaces[0].bounds.radius_px': missing"},
        {"width_px: 64\nheight_px: 48\nsurfaces:\n  - virtual_depth: 2\n", ":1: give exactly one of the keys"},
        {head + "surfaces: [\n", "YAML syntax error"},
        // a newline in a name would make the messages that quote it two lines
        {"name: \"a\\nb\"\n" + head + "surfaces:\n  - virtual_depth: 2\n",
         ":1: key 'name': expected a string without control characters (a newline, a tab)"},
        {head + "surfaces:\n  - virtual_depth: 2\n    name: \"x\\ty\"\n",
         ":7: key 'surfaces[0].name': expected a string without control characters"},
    };
    for (std::size_t i = 0; i < cases.size(); ++i) {
        const std::string path = dir.file("bad" + std::to_string(i) + ".yaml", cases[i].text);
        INFO(cases[i].text);
        REQUIRE_THROWS_AS(read_scene_yaml(path), InputError);
        REQUIRE_THROWS_WITH(read_scene_yaml(path), Catch::StartsWith(path) && Catch::Contains(cases[i].expected));
    }
}

TEST_CASE("a YAML scene whose micro-images do not fit its image is an error naming the diameter's line, as in plensim run", "[synth]") {
    // A 24 px micro-image is taller than the 20 px image (apps/frame_input.cpp refuses such a
    // calibration with the same words). The diameter is on line 3; the scene is named for its file.
    const TempDir dir("yaml_misfit");
    const std::string path = dir.file("s.yaml", "width_px: 64\nheight_px: 20\ncamera: {diameter_px: 24}\nsurfaces: [{virtual_depth: 2}]\n");
    REQUIRE_THROWS_WITH(read_scene_yaml(path),
                        path + ":3: scene 's': diameter 24 px is more than the 64x20 image's shorter side: no micro-image fits in it");
    // an offset of more than a million pixels is no crop: the offset's line, 4
    const std::string off = dir.file("o.yaml", "width_px: 64\nheight_px: 64\ncamera:\n  offset_px: [2000000, 0]\n  diameter_px: 12\nsurfaces: [{virtual_depth: 2}]\n");
    REQUIRE_THROWS_WITH(read_scene_yaml(off), off + ":4: scene 'o': offset (2e+06, 0) px: a coordinate beyond +-1e+06 px puts lens (0,0) "
                                                    "farther from the centre of the 64x64 image than any sensor is wide (is it in px?)");
}

TEST_CASE("a YAML scene whose lens (0,0) lies off its image renders, as a crop of a larger frame would", "[synth]") {
    // lens (0,0) 40 px right of the centre of a 64 px wide frame: the lattice still covers the frame
    const TempDir dir("yaml_offset_off_frame");
    const std::string path = dir.file("o.yaml", "width_px: 64\nheight_px: 64\ncamera:\n  offset_px: [40, 0]\n  diameter_px: 12\nsurfaces: [{virtual_depth: 2}]\n");
    const RenderedScene r = render_scene(read_scene_yaml(path));
    CHECK(r.raw.width == 64);
    CHECK(r.calibration.offset_px.x == 40.0);
}

TEST_CASE("unknown top-level keys in a YAML scene are errors", "[synth]") {
    const TempDir dir("yaml_unknown");
    const std::string path =
        dir.file("s.yaml", "width_px: 64\nheight_px: 48\nresolution: 3\ncamera: {diameter_px: 12}\nsurfaces: [{virtual_depth: 2}]\n");
    REQUIRE_THROWS_WITH(read_scene_yaml(path), Catch::Contains(path + ":3: key 'resolution': unknown key"));
}

TEST_CASE("a YAML scene's calibration_file is read relative to the scene file", "[synth]") {
    const TempDir dir("yaml_xml");
    fs::create_directories(dir.path / "scenes");
    const Calibration c = builtin_scene("small").calibration;
    (void)dir.file("cal.xml", calibration_to_xml_text(c));
    const std::string path =
        dir.file("scenes/s.yaml", "width_px: 160\nheight_px: 128\ncalibration_file: ../cal.xml\nsurfaces: [{virtual_depth: 2}]\n");
    const SceneDescription s = read_scene_yaml(path);
    CHECK(s.calibration.diameter_px == Approx(c.diameter_px).margin(1e-12));
    CHECK(s.calibration.rotation_rad == Approx(c.rotation_rad).margin(1e-12));
    CHECK(s.name == "s");   // default: the file's stem
}

TEST_CASE("the example scene files in configs/scenes parse and render", "[synth]") {
    const fs::path dir = fs::path(PLENSIM_SOURCE_DIR) / "configs" / "scenes";
    int files = 0;
    for (const auto& entry : fs::directory_iterator(dir)) {
        if (entry.path().extension() != ".yaml") continue;
        INFO(entry.path().string());
        ++files;
        SceneDescription s = read_scene_yaml(entry.path().string());
        s.supersampling = 1;   // geometry only: fast
        const RenderedScene r = render_scene(s);
        CHECK(std::count_if(r.truth.data.begin(), r.truth.data.end(), [](float t) { return t > 0.0f; }) > 0);
    }
    CHECK(files >= 1);
}

TEST_CASE("scene.json reads back as the same scene", "[synth]") {
    const TempDir dir("json_roundtrip");
    for (const std::string& name : builtin_scene_names()) {
        INFO(name);
        const SceneDescription original = builtin_scene(name);
        const std::string text = scene_to_json_text(original);
        const SceneDescription back = read_scene_yaml(dir.file(name + ".json", text));
        CHECK(scene_to_json_text(back) == text);
    }
}

TEST_CASE("scene.json of a camera whose lens type's depth range starts at 0 reads back as the same scene", "[synth]") {
    // read_calibration_xml accepts a depth_range min of 0, so a scene rendered from such a file has one
    const TempDir dir("json_min0");
    SceneDescription original = builtin_scene("small");
    original.calibration.lens_types[0].depth_min = 0.0;
    const std::string text = scene_to_json_text(original);
    const SceneDescription back = read_scene_yaml(dir.file("s.json", text));
    CHECK(back.calibration.lens_types[0].depth_min == 0.0);
    CHECK(scene_to_json_text(back) == text);
}

TEST_CASE("write_rendered_scene writes raw.png, calibration.xml, truth.pfm and scene.json", "[synth]") {
    const TempDir dir("write");
    const RenderedScene r = render_scene(builtin_scene("small"));
    const fs::path out = dir.path / "nested" / "small";   // the directory is created
    write_rendered_scene(r, out.string());
    CHECK(read_grey_image((out / "raw.png").string()) == r.raw);
    CHECK(read_pfm((out / "truth.pfm").string()) == r.truth);
    const Calibration c = read_calibration_xml((out / "calibration.xml").string());
    CHECK(c.diameter_px == Approx(17.3));
    std::ifstream json_in(out / "scene.json");
    const nlohmann::json j = nlohmann::json::parse(json_in);
    CHECK(j.at("name") == "small");
    CHECK(j.at("surfaces").size() == 2);
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(out)) names.insert(e.path().filename().string());
    CHECK(names == std::set<std::string>{"raw.png", "calibration.xml", "truth.pfm", "scene.json"});   // no temp files left
}

TEST_CASE("the render does not depend on the thread count", "[synth]") {
    const SceneDescription scene = builtin_scene("small");
    const RenderedScene one = render_scene(scene, 1);
    const RenderedScene three = render_scene(scene, 3);
    CHECK(one.raw == three.raw);
    CHECK(one.truth == three.truth);
}

TEST_CASE("corresponding pixels of neighbouring micro-images see the same intensity", "[synth]") {
    // A smooth texture so that bilinear interpolation between pixels is accurate.
    const double v = 3.0;
    SceneSurface s = plane(v);
    s.texture.scale_px = 40.0;
    s.texture.octaves = 1;
    const SceneDescription scene = clean_scene({s});
    const RenderedScene r = render_scene(scene);
    const LensLattice lattice = lattice_of(scene);
    const double valid_radius_px = 7.65;
    auto bilinear = [&](Vec2 q) {
        const int x0 = static_cast<int>(std::floor(q.x)), y0 = static_cast<int>(std::floor(q.y));
        const double fx = q.x - x0, fy = q.y - y0;
        auto at = [&](int x, int y) { return double(r.raw.at(x, y)); };
        return (at(x0, y0) * (1 - fx) + at(x0 + 1, y0) * fx) * (1 - fy) + (at(x0, y0 + 1) * (1 - fx) + at(x0 + 1, y0 + 1) * fx) * fy;
    };
    double matched = 0.0, shuffled = 0.0;
    int pairs = 0;
    for (int y = 10; y < r.raw.height - 10; ++y)
        for (int x = 10; x < r.raw.width - 10; ++x) {
            const PixelLens l = lens_of(lattice, x, y);
            if (l.r_px > valid_radius_px - 1.0) continue;
            for (const LatticeCoord step : {LatticeCoord{1, 0}, LatticeCoord{0, 1}, LatticeCoord{-1, 1}}) {
                // Eq. 6 in both lenses: x_v = c1 + v (p1 - c1) = c2 + v (p2 - c2)  =>  p2 = p1 + D (1 - 1/v).
                const LatticeCoord l2{l.lattice.a + step.a, l.lattice.b + step.b};
                const Vec2 d = lattice.centre_px(l2) - l.centre_px;
                const Vec2 p2 = Vec2{double(x), double(y)} + d * (1.0 - 1.0 / v);
                if ((p2 - lattice.centre_px(l2)).norm() > valid_radius_px - 1.0) continue;
                if (p2.x < 4 || p2.y < 4 || p2.x >= r.raw.width - 5 || p2.y >= r.raw.height - 5) continue;   // room for 'wrong'
                matched += std::abs(bilinear(p2) - r.raw.at(x, y));
                const Vec2 wrong = p2 - d * (3.0 / (lattice.diameter_px()));   // 3 px off along the baseline
                shuffled += std::abs(bilinear(wrong) - r.raw.at(x, y));
                ++pairs;
            }
        }
    REQUIRE(pairs > 2000);
    CHECK(matched / pairs < 1.0);                   // quantisation (0.5 DN) and interpolation only
    CHECK(shuffled / pairs > 5.0 * matched / pairs);  // a wrong disparity is clearly worse
}

TEST_CASE("a YAML scene that gives a key twice is an error naming both lines", "[synth]") {
    const TempDir dir("yaml_dup");
    const std::string path = dir.file("scene.yaml", "name: dup\nseed: 7\nseed: 8\n");
    CHECK_THROWS_WITH(read_scene_yaml(path), path + ":3: duplicate key 'seed' (first at line 2)");
}

TEST_CASE("a YAML scene key without a value is an error at its own line, not the next", "[synth]") {
    const TempDir dir("yaml_empty");
    const std::string path = dir.file("scene.yaml", "name: empty\nwidth_px:\nheight_px: 100\n");
    CHECK_THROWS_WITH(read_scene_yaml(path), path + ":2: key 'width_px': has no value");
}

TEST_CASE("a YAML scene's empty surface item is an error at its dash's line, not the next item's", "[synth]") {
    const TempDir dir("yaml_empty_item");
    const std::string path = dir.file("scene.yaml", "name: e\nwidth_px: 100\nheight_px: 100\ncamera: {diameter_px: 20}\n"
                                                    "surfaces:\n  -\n  - {name: wall, virtual_depth: 3}\n");
    CHECK_THROWS_WITH(read_scene_yaml(path), path + ":6: key 'surfaces[0]': expected a mapping");
}

TEST_CASE("a YAML scene with an alias inside the node its anchor names is an error naming its line", "[synth]") {
    const TempDir dir("yaml_alias");
    const std::string path = dir.file("scene.yaml", "name: loop\nsurfaces: &s [*s]\n");
    CHECK_THROWS_WITH(read_scene_yaml(path), path + ":2: a YAML alias stands inside the node its anchor names (a document without end)");
}

TEST_CASE("a YAML scene whose calibration_file is missing names the scene's line", "[synth]") {
    const TempDir dir("yaml_nocal");
    const std::string path = dir.file("scene.yaml", "width_px: 100\nheight_px: 100\ncalibration_file: nothere.xml\nsurfaces: []\n");
    CHECK_THROWS_WITH(read_scene_yaml(path), Catch::StartsWith(path + ":3: calibration_file: ") &&
                                                 Catch::EndsWith("nothere.xml does not exist"));
}

namespace {
// A scene with an inline calibration block whose lens_border_px (line 6) and tcp_virtual_depth
// (line 7) are the given texts.
std::string inline_calibration_scene(const std::string& border, const std::string& tcp) {
    return "width_px: 256\nheight_px: 256\ncalibration:\n  offset_px: [1.5, -2.0]\n  diameter_px: 23.2\n"
           "  lens_border_px: " + border + "\n  tcp_virtual_depth: " + tcp + "\n  rotation_rad: 0.1\n"
           "  lens_base_x: [0.995004165, 0.099833417]\n  lens_base_y: [0.41104, 0.91161]\n  lens_types:\n"
           "    - {offset: [0, 0], depth_range: [1, 3.2]}\n    - {offset: [0.995004165, 0.099833417], depth_range: [2.6, 4.2]}\n"
           "    - {offset: [-0.995004165, -0.099833417], depth_range: [3.5, 100]}\nsurfaces:\n  - virtual_depth: 3\n";
}
}  // namespace

TEST_CASE("an inline calibration's negative tcp_virtual_depth is an error at its line, as in the camera block", "[synth]") {
    // render would write it to calibration.xml, which the XML reader refuses (<tcp> must be >= 0).
    const TempDir dir("yaml_inline_tcp");
    const std::string path = dir.file("s.yaml", inline_calibration_scene("1.0", "-3"));
    CHECK_THROWS_WITH(read_scene_yaml(path), path + ":7: key 'calibration.tcp_virtual_depth': must lie in [0, 1e+06], got -3");
}

TEST_CASE("an inline calibration's lens_border_px of diameter/2 is an error at its line", "[synth]") {
    // 11.6 = 23.2 / 2: the border would leave no valid pixel (the XML reader needs [0, diameter/2)).
    const TempDir dir("yaml_inline_border");
    const std::string path = dir.file("s.yaml", inline_calibration_scene("11.6", "2.2"));
    CHECK_THROWS_WITH(read_scene_yaml(path), path + ":6: key 'calibration.lens_border_px': must be below diameter/2");
}
