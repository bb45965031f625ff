#include "kernels/synth_camera.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <random>
#include <thread>

#include "kernels/errors.h"
#include "kernels/image_io.h"

namespace plensim {
namespace {

// --- Counter-based hashing: every random number is a pure function of its indices, so the
// render is independent of evaluation order and identical on every run.
constexpr std::uint64_t splitmix64(std::uint64_t x) {
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}
constexpr std::uint64_t mix(std::uint64_t a, std::uint64_t b) { return splitmix64(a ^ splitmix64(b)); }
// 53 random bits -> [0, 1).
constexpr double unit_interval(std::uint64_t h) { return static_cast<double>(h >> 11) * 0x1.0p-53; }

constexpr std::uint64_t kNoiseStream = 0x6E6F697365ull;   // "noise"
constexpr std::uint64_t kJitterStream = 0x6A6974746572ull; // "jitter"
constexpr double kGoldenAngleRad = 2.399963229728653;      // pi * (3 - sqrt 5)
constexpr double kMaxHitVirtualDepth = 1e6;   // keeps x_v (and the noise lattice indices) finite and small
constexpr double kTextureStretch = 3.0;   // fBm value noise is low-contrast around 0.5: stretch, then clip

double lattice_value(std::uint64_t seed, std::int64_t i, std::int64_t j) {
    // One finaliser per noise-lattice corner: this is the renderer's innermost loop.
    return unit_interval(splitmix64(seed ^ (static_cast<std::uint64_t>(i) * 0x9E3779B97F4A7C15ull) ^
                                    (static_cast<std::uint64_t>(j) * 0xC2B2AE3D27D4EB4Full)));
}

double fade(double t) { return t * t * t * (t * (t * 6.0 - 15.0) + 10.0); }   // C2 quintic

double value_noise(std::uint64_t seed, double x, double y) {
    const double fx = std::floor(x);
    const double fy = std::floor(y);
    const auto i = static_cast<std::int64_t>(fx);
    const auto j = static_cast<std::int64_t>(fy);
    const double tx = fade(x - fx);
    const double ty = fade(y - fy);
    const double top = lattice_value(seed, i, j) * (1.0 - tx) + lattice_value(seed, i + 1, j) * tx;
    const double bottom = lattice_value(seed, i, j + 1) * (1.0 - tx) + lattice_value(seed, i + 1, j + 1) * tx;
    return top * (1.0 - ty) + bottom * ty;
}

// Box-Muller from raw mt19937_64 output (std::normal_distribution differs between libraries).
class GaussianSource {
public:
    explicit GaussianSource(std::uint64_t seed) : engine_(seed) {}
    double next() {
        if (has_spare_) {
            has_spare_ = false;
            return spare_;
        }
        const double u1 = (static_cast<double>(engine_() >> 11) + 1.0) * 0x1.0p-53;   // (0, 1]: log is finite
        const double u2 = static_cast<double>(engine_() >> 11) * 0x1.0p-53;
        const double radius = std::sqrt(-2.0 * std::log(u1));
        const double angle = 2.0 * std::numbers::pi * u2;
        spare_ = radius * std::sin(angle);
        has_spare_ = true;
        return radius * std::cos(angle);
    }

private:
    std::mt19937_64 engine_;
    double spare_ = 0.0;
    bool has_spare_ = false;
};

std::uint64_t surface_seed(const SceneDescription& scene, std::size_t index) {
    return mix(mix(scene.seed, scene.surfaces[index].texture.seed), index);
}

[[noreturn]] void scene_error(const SceneDescription& scene, const std::string& what) {
    throw InputError("scene '" + scene.name + "': " + what);
}

const char* kind_name(SurfaceKind k) { return k == SurfaceKind::plane ? "plane" : "slanted"; }
const char* kind_name(BoundsKind k) {
    return k == BoundsKind::none ? "none" : k == BoundsKind::rectangle ? "rectangle" : "disc";
}
const char* kind_name(TextureKind k) { return k == TextureKind::noise ? "noise" : "dot"; }

nlohmann::ordered_json vec_json(Vec2 v) { return nlohmann::ordered_json::array({v.x, v.y}); }

}  // namespace

bool SurfaceBounds::contains(Vec2 x_v) const {
    switch (kind) {
        case BoundsKind::none: return true;
        case BoundsKind::rectangle:
            return x_v.x >= min_px.x && x_v.x <= max_px.x && x_v.y >= min_px.y && x_v.y <= max_px.y;
        case BoundsKind::disc: {
            const Vec2 d = x_v - centre_px;
            return d.dot(d) <= radius_px * radius_px;   // squared: hypot is slow in the inner loop
        }
    }
    return false;
}

double SurfaceTexture::value_at(Vec2 x_v, std::uint64_t mixed_seed) const {
    double s = 0.5;
    if (kind == TextureKind::dot) {
        const Vec2 d = x_v - dot_centre_px;
        s = d.dot(d) <= dot_radius_px * dot_radius_px ? 1.0 : 0.0;
    } else {
        // Multi-octave value noise (fBm): texture at several scales for the census matcher.
        double sum = 0.0, weight = 0.0, amplitude = 1.0;
        Vec2 p = x_v * (1.0 / scale_px);
        for (int o = 0; o < octaves; ++o) {
            // Each octave is rotated by atan(3/4) (exact cos 0.8, sin 0.6) so that the value-noise
            // grid does not line up across octaves into axis-parallel structure.
            p = Vec2{0.8 * p.x - 0.6 * p.y, 0.6 * p.x + 0.8 * p.y};
            const std::uint64_t octave_seed = mixed_seed + static_cast<std::uint64_t>(o) * 0xD6E8FEB86659FD93ull;
            sum += amplitude * value_noise(octave_seed, p.x, p.y);
            weight += amplitude;
            amplitude *= 0.5;
            p = p * 2.0;
        }
        s = std::clamp(0.5 + kTextureStretch * (sum / weight - 0.5), 0.0, 1.0);
    }
    return std::clamp(mean + contrast * (s - 0.5), 0.0, 1.0);
}

Calibration make_calibration(const SyntheticMla& mla) {
    Calibration c;
    c.offset_px = mla.offset_px;
    c.diameter_px = mla.diameter_px;
    c.rotation_rad = mla.rotation_rad;
    c.lens_border_px = mla.lens_border_px;
    c.tcp_virtual_depth = mla.tcp_virtual_depth;
    // Canonical lattice axes e1 (rotation) and e2 (rotation + 60 deg), XML frame, lens units.
    const Vec2 e1{std::cos(mla.rotation_rad), std::sin(mla.rotation_rad)};
    const Vec2 e2{std::cos(mla.rotation_rad + std::numbers::pi / 3.0), std::sin(mla.rotation_rad + std::numbers::pi / 3.0)};
    c.lens_base_x = e1;
    c.lens_base_y = e2;
    // Type offsets in three colour classes ((a - b) mod 3 differs by +-1 along e1).
    const Vec2 p0 = e1 * mla.type0_lattice.a + e2 * mla.type0_lattice.b;
    const std::array<Vec2, 3> offsets{p0, p0 + e1, p0 - e1};
    for (std::size_t k = 0; k < 3; ++k) {
        c.lens_types[k].offset = offsets[k];
        c.lens_types[k].depth_min = mla.depth_ranges[k][0];
        c.lens_types[k].depth_max = mla.depth_ranges[k][1];
    }
    return c;
}

std::array<double, 3> default_focus_depths(const Calibration& calibration) {
    constexpr double kFarCap = 8.0;   // an open-ended far type (R5: 3.5..100) focuses within the scene range
    std::array<double, 3> focus{};
    for (std::size_t k = 0; k < 3; ++k) {
        const auto& t = calibration.lens_types[k];
        const double top = std::max(t.depth_min, std::min(t.depth_max, kFarCap));
        focus[k] = 0.5 * (t.depth_min + top);
    }
    return focus;
}

void validate_scene(const SceneDescription& scene) {
    if (scene.width_px <= 0 || scene.height_px <= 0) scene_error(scene, "image size must be positive");
    if (scene.surfaces.empty()) scene_error(scene, "needs at least one surface");
    if (scene.supersampling < 1) scene_error(scene, "supersampling must be >= 1");
    if (!(scene.noise_sigma_dn >= 0.0)) scene_error(scene, "noise_sigma_dn must be >= 0");
    if (!(scene.blur_gain_px >= 0.0)) scene_error(scene, "blur_gain_px must be >= 0");
    if (!(scene.vignetting >= 0.0 && scene.vignetting <= 1.0)) scene_error(scene, "vignetting must lie in [0, 1]");
    if (!(scene.exposure_dn > 0.0)) scene_error(scene, "exposure_dn must be > 0");
    for (double f : scene.focus_virtual_depth)
        if (!(f > 0.0)) scene_error(scene, "focus_virtual_depth must be > 0");
    const Calibration& c = scene.calibration;
    if (!(c.diameter_px >= 2.0)) scene_error(scene, "diameter must be >= 2 px");
    if (!(c.lens_border_px >= 0.0 && c.lens_border_px < c.diameter_px / 2.0))
        scene_error(scene, "lens_border must lie in [0, diameter/2)");
    // The same check as for a recorded image: a rendered frame the model would refuse is no use.
    if (const CalibrationMisfit misfit = calibration_misfit(c, scene.width_px, scene.height_px); !misfit.what.empty())
        scene_error(scene, misfit.what);
    for (const SceneSurface& s : scene.surfaces) {
        const std::string what = "surface '" + s.name + "': ";
        if (!(s.virtual_depth > 0.0 && std::isfinite(s.virtual_depth))) scene_error(scene, what + "virtual_depth must be > 0");
        if (s.bounds.kind == BoundsKind::rectangle && !(s.bounds.min_px.x < s.bounds.max_px.x && s.bounds.min_px.y < s.bounds.max_px.y))
            scene_error(scene, what + "rectangle min_px must lie below max_px");
        if (s.bounds.kind == BoundsKind::disc && !(s.bounds.radius_px > 0.0)) scene_error(scene, what + "disc radius must be > 0");
        if (s.texture.kind == TextureKind::noise && !(s.texture.scale_px >= 0.01 && s.texture.octaves >= 1 && s.texture.octaves <= 12))
            scene_error(scene, what + "noise texture needs scale_px >= 0.01 and octaves in 1..12");
        if (!(s.texture.mean >= 0.0 && s.texture.mean <= 1.0 && s.texture.contrast >= 0.0 && s.texture.contrast <= 1.0))
            scene_error(scene, what + "texture mean and contrast must lie in [0, 1]");
    }
}

std::optional<SurfaceHit> trace_ray(const std::vector<SceneSurface>& surfaces, Vec2 c, Vec2 sensor_px) {
    const Vec2 d = sensor_px - c;
    std::optional<SurfaceHit> best;
    for (std::size_t i = 0; i < surfaces.size(); ++i) {
        const SceneSurface& s = surfaces[i];
        double v = s.virtual_depth;
        if (s.kind == SurfaceKind::slanted) {
            // x_v = c + v d (Eq. 6) and v = v0 + g.(x_v - p0)  =>  v (1 - g.d) = v0 + g.(c - p0).
            const double denominator = 1.0 - s.gradient_per_px.dot(d);
            v = (s.virtual_depth + s.gradient_per_px.dot(c - s.reference_px)) / denominator;
        }
        if (!(v > 0.0 && v <= kMaxHitVirtualDepth)) continue;   // v <= 0: not behind the MLA; huge: grazing ray
        const Vec2 x_v = c + d * v;                        // Eqs. 7-8
        if (!s.bounds.contains(x_v)) continue;
        if (!best || v > best->virtual_depth) best = SurfaceHit{v, x_v, static_cast<int>(i)};   // front-most: largest v
    }
    return best;
}

RenderedScene render_scene(const SceneDescription& scene, int threads) {
    validate_scene(scene);
    Calibration named = scene.calibration;
    if (named.source.file == CalibrationSource{}.file) named.source.file = "scene '" + scene.name + "'";
    const LensLattice lattice(named, scene.width_px, scene.height_px);
    const int w = scene.width_px;
    const int h = scene.height_px;
    const double lens_radius_px = scene.calibration.diameter_px / 2.0;
    const double valid_radius_px = std::abs(lens_radius_px - scene.calibration.lens_border_px);   // Eq. 12
    const int n = scene.supersampling;
    const int strata = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
    // Vogel spiral over the unit blur disc (rotated per pixel below): radius sqrt((k + 0.5) / n).
    std::vector<Vec2> spiral(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) {
        const double radius = std::sqrt((k + 0.5) / n);
        spiral[static_cast<std::size_t>(k)] = {radius * std::cos(k * kGoldenAngleRad), radius * std::sin(k * kGoldenAngleRad)};
    }
    const double lens_radius2 = lens_radius_px * lens_radius_px;

    std::vector<std::uint64_t> texture_seeds(scene.surfaces.size());
    for (std::size_t i = 0; i < texture_seeds.size(); ++i) texture_seeds[i] = surface_seed(scene, i);
    auto brightness = [&](Vec2 c, Vec2 q) {
        const auto hit = trace_ray(scene.surfaces, c, q);
        if (!hit) return 0.0;
        const auto idx = static_cast<std::size_t>(hit->surface);
        return scene.surfaces[idx].texture.value_at(hit->virtual_px, texture_seeds[idx]);
    };

    RenderedScene out;
    out.raw = GreyImage(w, h, 0);
    out.truth = DepthMap(w, h, 0.0f);
    out.calibration = scene.calibration;
    out.scene = scene;
    const std::uint64_t jitter_seed = mix(scene.seed, kJitterStream);
    std::vector<double> signal_dn(out.raw.size(), 0.0);

    // One row of noise-free signal and truth: a pure function of the scene, so rows may run in any order.
    auto render_row = [&](int y) {
        for (int x = 0; x < w; ++x) {
            const Vec2 p{static_cast<double>(x), static_cast<double>(y)};
            const LatticeCoord lens = lattice.nearest_lens(p);
            const Vec2 c = lattice.centre_px(lens);
            const double r_px = (p - c).norm();
            if (r_px > lens_radius_px) continue;   // outside the disc: the dark gap between lenses
            const auto centre_hit = trace_ray(scene.surfaces, c, p);
            if (centre_hit && r_px <= valid_radius_px) out.truth.at(x, y) = static_cast<float>(centre_hit->virtual_depth);
            // Defocus: each lens type is sharp at its own virtual depth; blur grows with |1/v - 1/v_focus|.
            double blur_px = 0.0;
            if (centre_hit) {
                const double focus = scene.focus_virtual_depth[static_cast<std::size_t>(lattice.type_of(lens))];
                blur_px = scene.blur_gain_px * std::abs(1.0 / centre_hit->virtual_depth - 1.0 / focus);
            }
            double sum = 0.0;
            if (n == 1) {
                sum = brightness(c, p);
            } else {
                const std::uint64_t pixel_seed = mix(jitter_seed, static_cast<std::uint64_t>(y) * w + x);
                const double spiral_turn_rad = 2.0 * std::numbers::pi * unit_interval(mix(pixel_seed, ~0ull));
                const Vec2 turn{blur_px * std::cos(spiral_turn_rad), blur_px * std::sin(spiral_turn_rad)};
                for (int k = 0; k < n; ++k) {
                    // Stratified jitter over the pixel area + a Vogel spiral over the blur disc.
                    const std::uint64_t hk = mix(pixel_seed, static_cast<std::uint64_t>(k));
                    const double jx = ((k % strata) + unit_interval(hk)) / strata - 0.5;
                    const double jy = ((k / strata) + unit_interval(splitmix64(hk))) / strata - 0.5;
                    const Vec2 u = spiral[static_cast<std::size_t>(k)];
                    const Vec2 q{x + jx + u.x * turn.x - u.y * turn.y, y + jy + u.x * turn.y + u.y * turn.x};
                    const Vec2 from_centre = q - c;
                    if (from_centre.dot(from_centre) <= lens_radius2) sum += brightness(c, q);   // past the rim: no light
                }
                sum /= n;
            }
            const double rho = r_px / lens_radius_px;
            const double vignette = std::max(0.0, 1.0 - scene.vignetting * rho * rho);
            signal_dn[out.raw.index(x, y)] = scene.exposure_dn * vignette * sum;
        }
    };

    const unsigned hardware = std::max(1u, std::thread::hardware_concurrency());
    const int workers = std::clamp(threads > 0 ? threads : static_cast<int>(hardware), 1, h);
    if (workers == 1) {
        for (int y = 0; y < h; ++y) render_row(y);
    } else {
        std::vector<std::jthread> pool;
        for (int t = 0; t < workers; ++t)
            pool.emplace_back([&, t] {
                for (int y = t; y < h; y += workers) render_row(y);   // interleaved rows balance the load
            });
    }   // jthreads join here

    // Sensor noise in raster order from one generator: identical whatever the thread count.
    GaussianSource noise(mix(scene.seed, kNoiseStream));
    for (std::size_t i = 0; i < signal_dn.size(); ++i) {
        const double noisy_dn = scene.noise_sigma_dn > 0.0 ? signal_dn[i] + scene.noise_sigma_dn * noise.next() : signal_dn[i];
        out.raw.data[i] = static_cast<std::uint8_t>(std::clamp(std::floor(noisy_dn + 0.5), 0.0, 255.0));
    }
    return out;
}

std::string scene_to_json_text(const SceneDescription& scene) {
    // Same schema as read_scene_yaml (YAML is a superset of JSON), so scene.json reloads as a scene.
    using Json = nlohmann::ordered_json;
    const Calibration& c = scene.calibration;
    Json types = Json::array();
    for (const auto& t : c.lens_types)
        types.push_back(Json{{"offset", vec_json(t.offset)}, {"depth_range", Json::array({t.depth_min, t.depth_max})}});
    Json calibration{{"offset_px", vec_json(c.offset_px)},
                     {"diameter_px", c.diameter_px},
                     {"rotation_rad", c.rotation_rad},
                     {"lens_border_px", c.lens_border_px},
                     {"tcp_virtual_depth", c.tcp_virtual_depth},
                     {"lens_base_x", vec_json(c.lens_base_x)},
                     {"lens_base_y", vec_json(c.lens_base_y)},
                     {"sub_grid_base", vec_json(c.sub_grid_base)},
                     {"lens_types", types}};
    Json surfaces = Json::array();
    for (const SceneSurface& s : scene.surfaces) {
        Json j{{"name", s.name}, {"kind", kind_name(s.kind)}, {"virtual_depth", s.virtual_depth}};
        if (s.kind == SurfaceKind::slanted) {
            j["gradient_per_px"] = vec_json(s.gradient_per_px);
            j["reference_px"] = vec_json(s.reference_px);
        }
        Json b{{"kind", kind_name(s.bounds.kind)}};
        if (s.bounds.kind == BoundsKind::rectangle) {
            b["min_px"] = vec_json(s.bounds.min_px);
            b["max_px"] = vec_json(s.bounds.max_px);
        } else if (s.bounds.kind == BoundsKind::disc) {
            b["centre_px"] = vec_json(s.bounds.centre_px);
            b["radius_px"] = s.bounds.radius_px;
        }
        j["bounds"] = b;
        Json t{{"kind", kind_name(s.texture.kind)}, {"seed", s.texture.seed}, {"mean", s.texture.mean},
               {"contrast", s.texture.contrast}};
        if (s.texture.kind == TextureKind::noise) {
            t["scale_px"] = s.texture.scale_px;
            t["octaves"] = s.texture.octaves;
        } else {
            t["dot_centre_px"] = vec_json(s.texture.dot_centre_px);
            t["dot_radius_px"] = s.texture.dot_radius_px;
        }
        j["texture"] = t;
        surfaces.push_back(j);
    }
    Json root{{"name", scene.name},
              {"width_px", scene.width_px},
              {"height_px", scene.height_px},
              {"seed", scene.seed},
              {"supersampling", scene.supersampling},
              {"noise_sigma_dn", scene.noise_sigma_dn},
              {"exposure_dn", scene.exposure_dn},
              {"blur_gain_px", scene.blur_gain_px},
              {"vignetting", scene.vignetting},
              {"focus_virtual_depth", scene.focus_virtual_depth},
              {"calibration", calibration},
              {"surfaces", surfaces}};
    return root.dump(2) + "\n";
}

std::uint64_t render_peak_bytes(const SceneDescription& scene) {
    const auto pixels = static_cast<std::uint64_t>(scene.width_px) * static_cast<std::uint64_t>(scene.height_px);
    // GreyImage raw + DepthMap truth + the double signal plane of render_scene.
    return pixels * (sizeof(GreyImage::value_type) + sizeof(DepthMap::value_type) + sizeof(double));
}

void write_rendered_scene(const RenderedScene& rendered, const std::string& out_dir) {
    const std::filesystem::path dir(out_dir);
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw InputError(located(out_dir, 0, "cannot create output directory: " + ec.message()));
    const RenderedSceneFiles paths = rendered_scene_files(out_dir);
    OutputFileSet files;   // the four files of one scene or none: never a mix with an earlier render's
    files.add_png(paths.raw, rendered.raw);
    files.add_text(paths.calibration, calibration_to_xml_text(rendered.calibration));
    files.add_pfm(paths.truth, rendered.truth);
    files.add_text(paths.scene, scene_to_json_text(rendered.scene));
    files.commit();
}

RenderedSceneFiles rendered_scene_files(const std::string& out_dir) {
    const std::filesystem::path dir(out_dir);
    return {(dir / "raw.png").string(), (dir / "calibration.xml").string(), (dir / "truth.pfm").string(),
            (dir / "scene.json").string()};
}

}  // namespace plensim
