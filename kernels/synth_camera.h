#pragma once
// Synthetic focused-plenoptic camera: renders a raw micro-image array and its ground-truth
// virtual depth from a scene of textured planes living in virtual space (Eqs. 6-8).
// See docs/synthetic-camera.md for the model and its conventions.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "kernels/calibration.h"
#include "kernels/lattice.h"
#include "kernels/plane.h"
#include "kernels/vec2.h"

namespace plensim {

enum class SurfaceKind { plane, slanted };   // plane: constant v; slanted: v = v0 + g.(x_v - p0)
enum class BoundsKind { none, rectangle, disc };
enum class TextureKind { noise, dot };

// Lateral extent of a surface, in virtual lateral coordinates (sensor pixels, image frame).
struct SurfaceBounds {
    BoundsKind kind = BoundsKind::none;
    Vec2 min_px;            // rectangle: corner with the smallest x and y
    Vec2 max_px;            // rectangle: corner with the largest x and y
    Vec2 centre_px;         // disc
    double radius_px = 0.0; // disc
    [[nodiscard]] bool contains(Vec2 x_v) const;
};

// Procedural texture; reproducible from (scene seed, texture seed, surface index).
struct SurfaceTexture {
    TextureKind kind = TextureKind::noise;
    std::uint64_t seed = 0;
    double scale_px = 12.0;   // noise: coarsest cell size in virtual px (appears scale/v px in a micro-image)
    int octaves = 3;          // noise: each octave halves the cell size
    double mean = 0.5;        // relative brightness 0..1
    double contrast = 0.8;    // peak-to-peak relative brightness
    Vec2 dot_centre_px;       // dot: a bright disc (mean + contrast/2) on a dark plane (mean - contrast/2)
    double dot_radius_px = 0.0;
    [[nodiscard]] double value_at(Vec2 x_v, std::uint64_t mixed_seed) const;   // 0..1
};

struct SceneSurface {
    std::string name;
    SurfaceKind kind = SurfaceKind::plane;
    double virtual_depth = 2.0;   // v0: v at reference_px (the plane's v for kind plane)
    Vec2 gradient_per_px;         // slanted only: dv per virtual px
    Vec2 reference_px;            // slanted only: p0
    SurfaceBounds bounds;
    SurfaceTexture texture;
};

struct SceneDescription {
    std::string name;
    int width_px = 0;
    int height_px = 0;
    Calibration calibration;
    std::vector<SceneSurface> surfaces;
    std::array<double, 3> focus_virtual_depth{2.1, 3.4, 5.75};  // per lens type: in focus at this v
    double blur_gain_px = 2.5;     // blur-disc radius = gain * |1/v - 1/v_focus| (sensor px)
    double vignetting = 0.35;      // brightness factor 1 - vignetting * (r / r_L)^2 inside a micro-image
    double exposure_dn = 230.0;    // DN of relative brightness 1 at a micro-image centre
    double noise_sigma_dn = 1.0;   // additive Gaussian sensor noise
    std::uint64_t seed = 1;
    int supersampling = 16;        // jittered sub-samples per pixel (pixel area and blur disc)
};

struct RenderedScene {
    GreyImage raw;
    DepthMap truth;       // v of the surface each Eq. 12-valid pixel sees; 0 elsewhere
    Calibration calibration;
    SceneDescription scene;
};

// The parameters a synthetic calibration is built from.
struct SyntheticMla {
    double diameter_px = 23.213624954224;
    double rotation_rad = 0.0;
    Vec2 offset_px;                  // XML frame (y up), lens (0,0) relative to the image centre
    double lens_border_px = 1.0;
    double tcp_virtual_depth = 2.2;
    LatticeCoord type0_lattice;      // canonical lattice point of a type-0 lens (the "type phase")
    std::array<std::array<double, 2>, 3> depth_ranges{{{1.0, 3.2}, {2.6, 4.2}, {3.5, 100.0}}};
};

// Bases along the lattice axes; type offsets type0_lattice, +e1, -e1 (three colour classes).
Calibration make_calibration(const SyntheticMla& mla);
// Middle of each type's depth range, the range's top capped at 8 (an open-ended far type).
std::array<double, 3> default_focus_depths(const Calibration& calibration);

// Throws InputError("scene 'name': what is wrong") on nonsensical parameters.
void validate_scene(const SceneDescription& scene);

struct SurfaceHit {
    double virtual_depth = 0.0;
    Vec2 virtual_px;     // x_v
    int surface = -1;    // index into scene.surfaces
};
// The front-most (largest v, Eq. 9) surface seen through the lens centred at lens_centre_px
// by the sensor point sensor_px (Eqs. 6-8); nullopt when no surface is hit.
std::optional<SurfaceHit> trace_ray(const std::vector<SceneSurface>& surfaces, Vec2 lens_centre_px, Vec2 sensor_px);

// Deterministic: bit-identical output for the same description, whatever the thread count
// (threads <= 0: one per hardware thread). Throws InputError when the description is invalid.
RenderedScene render_scene(const SceneDescription& scene, int threads = 0);

// The memory render_scene holds at its peak: the raw image, the truth and the noise-free signal,
// one sample of each per pixel (writing the outputs afterwards needs less).
std::uint64_t render_peak_bytes(const SceneDescription& scene);

std::string scene_to_json_text(const SceneDescription& scene);

// Creates out_dir and writes raw.png, calibration.xml, truth.pfm and scene.json (each atomically).
void write_rendered_scene(const RenderedScene& rendered, const std::string& out_dir);
// The paths of those four files in out_dir.
struct RenderedSceneFiles {
    std::string raw, calibration, truth, scene;
    [[nodiscard]] std::vector<std::string> all() const { return {raw, calibration, truth, scene}; }
};
RenderedSceneFiles rendered_scene_files(const std::string& out_dir);

}  // namespace plensim
