#include "kernels/scenes.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <utility>

#include "kernels/errors.h"
#include "kernels/lattice.h"
#include "kernels/yaml_file.h"

namespace plensim {
namespace {

// --- Built-in scenes -------------------------------------------------------------------------

// The paper's camera (R5): lattice geometry and depth ranges of r5_tree_Calibration.xml.
constexpr double kR5DiameterPx = 23.213624954224;
constexpr Vec2 kR5OffsetPx{13.100938434498, -20.346443871728};
constexpr double kR5TcpVirtualDepth = 2.207478046417;
constexpr std::uint64_t kBuiltinSeed = 20210215;   // fixed: built-in scenes are reproducible
// Noise cell = this many times v virtual px, i.e. ~5 px features in every micro-image (the census
// window works at the 2-10 px scale).
constexpr double kTextureCellPerVirtualDepth = 5.0;

SyntheticMla r5_mla() {
    SyntheticMla m;
    m.diameter_px = kR5DiameterPx;
    m.rotation_rad = std::numbers::pi / 2.0;
    m.offset_px = kR5OffsetPx;
    m.lens_border_px = 1.0;
    m.tcp_virtual_depth = kR5TcpVirtualDepth;
    m.type0_lattice = {0, 0};
    return m;   // depth ranges default to R5's 1-3.2, 2.6-4.2, 3.5-100
}

SurfaceBounds rectangle(double x0, double y0, double x1, double y1) {
    SurfaceBounds b;
    b.kind = BoundsKind::rectangle;
    b.min_px = {x0, y0};
    b.max_px = {x1, y1};
    return b;
}

SurfaceBounds disc(double cx, double cy, double radius_px) {
    SurfaceBounds b;
    b.kind = BoundsKind::disc;
    b.centre_px = {cx, cy};
    b.radius_px = radius_px;
    return b;
}

SurfaceTexture noise_texture(std::uint64_t seed, double v) {
    SurfaceTexture t;
    t.kind = TextureKind::noise;
    t.seed = seed;
    t.scale_px = kTextureCellPerVirtualDepth * v;
    return t;
}

SceneSurface fronto(std::string name, double v, SurfaceBounds bounds, std::uint64_t seed) {
    SceneSurface s;
    s.name = std::move(name);
    s.kind = SurfaceKind::plane;
    s.virtual_depth = v;
    s.bounds = bounds;
    s.texture = noise_texture(seed, v);
    return s;
}

SceneSurface slanted(std::string name, double v0, Vec2 gradient, Vec2 reference, std::uint64_t seed) {
    SceneSurface s;
    s.name = std::move(name);
    s.kind = SurfaceKind::slanted;
    s.virtual_depth = v0;
    s.gradient_per_px = gradient;
    s.reference_px = reference;
    s.texture = noise_texture(seed, v0);
    return s;
}

SceneDescription base_scene(std::string name, int w, int h, const SyntheticMla& mla) {
    SceneDescription s;
    s.name = std::move(name);
    s.width_px = w;
    s.height_px = h;
    s.calibration = make_calibration(mla);
    s.focus_virtual_depth = default_focus_depths(s.calibration);
    s.seed = kBuiltinSeed;
    return s;
}

SceneDescription r5_default() {
    SceneDescription s = base_scene("r5_default", 512, 512, r5_mla());
    // Background v 1.9 (top left) .. 3.1 (bottom right); three objects in front, the front box
    // occluding the disc, the disc occluding a corner of the left box.
    s.surfaces.push_back(slanted("background", 2.5, {0.0016, 0.0008}, {255.5, 255.5}, 1));
    s.surfaces.push_back(fronto("left_box", 3.6, rectangle(40, 60, 220, 250), 2));
    s.surfaces.push_back(fronto("disc", 4.6, disc(320, 290, 120), 3));
    s.surfaces.push_back(fronto("front_box", 5.8, rectangle(200, 330, 380, 470), 4));
    return s;
}

SceneDescription r5_planes() {
    SceneDescription s = base_scene("r5_planes", 512, 512, r5_mla());
    s.surfaces.push_back(fronto("background", 2.2, {}, 11));
    s.surfaces.push_back(fronto("top_left", 3.0, rectangle(30, 30, 230, 230), 12));
    s.surfaces.push_back(fronto("top_right", 4.0, rectangle(280, 30, 480, 230), 13));
    s.surfaces.push_back(fronto("bottom_left", 5.0, rectangle(30, 280, 230, 480), 14));
    s.surfaces.push_back(fronto("bottom_right", 6.5, rectangle(280, 280, 480, 480), 15));
    s.surfaces.push_back(fronto("centre_disc", 7.5, disc(255, 255, 50), 16));   // overlaps all four
    return s;
}

SceneDescription rotated_noninteger() {
    SyntheticMla m;
    m.diameter_px = 34.86;
    m.rotation_rad = 0.13;
    m.offset_px = {-7.3, 4.1};
    m.lens_border_px = 1.5;
    m.tcp_virtual_depth = 2.4;
    m.type0_lattice = {1, 0};   // a type phase different from R5's
    SceneDescription s = base_scene("rotated_noninteger", 640, 480, m);
    // Background v 2.0 .. 4.0 across the diagonal.
    s.surfaces.push_back(slanted("background", 3.0, {-0.002, 0.0015}, {319.5, 239.5}, 21));
    s.surfaces.push_back(fronto("left_box", 4.4, rectangle(60, 250, 300, 440), 22));
    s.surfaces.push_back(fronto("disc", 5.2, disc(430, 200, 130), 23));
    s.surfaces.push_back(fronto("front_box", 6.8, rectangle(380, 300, 520, 420), 24));
    return s;
}

SceneDescription small() {
    SyntheticMla m;
    m.diameter_px = 17.3;
    m.rotation_rad = 0.05;
    m.offset_px = {1.7, -2.4};
    m.lens_border_px = 1.0;
    SceneDescription s = base_scene("small", 160, 128, m);
    s.surfaces.push_back(fronto("background", 2.4, {}, 31));
    s.surfaces.push_back(fronto("disc", 4.0, disc(100, 60, 35), 32));
    return s;
}

using SceneFactory = SceneDescription (*)();
constexpr std::pair<const char*, SceneFactory> kBuiltinScenes[] = {
    {"r5_default", r5_default}, {"r5_planes", r5_planes}, {"rotated_noninteger", rotated_noninteger}, {"small", small}};

// --- YAML -------------------------------------------------------------------------------------

std::string join(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

class SceneYamlReader {
public:
    SceneYamlReader(std::string file, std::string text) : file_(std::move(file)), text_(std::move(text)) {}

    SceneDescription read(const YAML::Node& root) const {
        if (!root.IsMap()) throw InputError(located(file_, line(root), "expected a mapping at the top level"));
        check_keys(root, "", {"name", "width_px", "height_px", "seed", "supersampling", "noise_sigma_dn", "exposure_dn",
                              "blur_gain_px", "vignetting", "focus_virtual_depth", "camera", "calibration",
                              "calibration_file", "surfaces"});
        SceneDescription s;
        s.name = has(root, "name") ? text(root["name"], "name") : std::filesystem::path(file_).stem().string();
        s.width_px = integer(need(root, "width_px", ""), "width_px", 1, 1 << 16);
        s.height_px = integer(need(root, "height_px", ""), "height_px", 1, 1 << 16);
        if (has(root, "seed")) s.seed = seed(root["seed"], "seed");
        if (has(root, "supersampling")) s.supersampling = integer(root["supersampling"], "supersampling", 1, 1024);
        if (has(root, "noise_sigma_dn")) s.noise_sigma_dn = number(root["noise_sigma_dn"], "noise_sigma_dn", 0.0, 255.0);
        if (has(root, "exposure_dn")) s.exposure_dn = positive(root["exposure_dn"], "exposure_dn");
        if (has(root, "blur_gain_px")) s.blur_gain_px = number(root["blur_gain_px"], "blur_gain_px", 0.0, 1000.0);
        if (has(root, "vignetting")) s.vignetting = number(root["vignetting"], "vignetting", 0.0, 1.0);

        const int sources = has(root, "camera") + has(root, "calibration") + has(root, "calibration_file");
        if (sources != 1)
            throw InputError(located(file_, line(root), "give exactly one of the keys 'camera', 'calibration', 'calibration_file'"));
        const char* source = has(root, "camera") ? "camera" : has(root, "calibration") ? "calibration" : "calibration_file";
        const YAML::Node source_node = root[source];
        if (has(root, "camera")) {
            s.calibration = make_calibration(camera(source_node, "camera"));
        } else if (has(root, "calibration")) {
            s.calibration = calibration(source_node, "calibration");
        } else {
            std::filesystem::path xml = text(source_node, "calibration_file");
            if (xml.is_relative()) xml = std::filesystem::path(file_).parent_path() / xml;
            if (!std::filesystem::is_regular_file(xml))   // name the scene's line too, not only the missing file
                throw InputError(located(file_, line(source_node), "calibration_file: " + xml.string() +
                                                                       (std::filesystem::is_directory(xml) ? " is a directory" : " does not exist")));
            s.calibration = read_calibration_xml(xml.string());
        }
        // The lattice checks that the bases are lattice directions and the types a 3-colouring.
        if (s.calibration.source.file == CalibrationSource{}.file) {   // given inline: errors point at the key
            s.calibration.source.file = file_;
            s.calibration.source.lens_base_x_line = s.calibration.source.lens_base_y_line = line(source_node);
            s.calibration.source.lens_type_line.fill(line(source_node));
            s.calibration.source.diameter_line = line(source_node["diameter_px"]);
            s.calibration.source.offset_line = has(source_node, "offset_px") ? line(source_node["offset_px"]) : line(source_node);
            s.calibration.source.lens_border_line =
                has(source_node, "lens_border_px") ? line(source_node["lens_border_px"]) : line(source_node);
        }
        // A lens pitch or offset the frame cannot hold: the line of the key (or of the XML element).
        if (const CalibrationMisfit misfit = calibration_misfit(s.calibration, s.width_px, s.height_px); !misfit.what.empty())
            throw InputError(located(s.calibration.source.file, misfit.line, "scene '" + s.name + "': " + misfit.what));
        (void)LensLattice(s.calibration, s.width_px, s.height_px);

        s.focus_virtual_depth = default_focus_depths(s.calibration);
        if (has(root, "focus_virtual_depth")) {
            const YAML::Node f = root["focus_virtual_depth"];
            if (!f.IsSequence() || f.size() != 3) fail(f, "focus_virtual_depth", "expected a list of 3 virtual depths (one per lens type)");
            for (std::size_t k = 0; k < 3; ++k)
                s.focus_virtual_depth[k] = positive(f[k], "focus_virtual_depth[" + std::to_string(k) + "]");
        }

        const YAML::Node list = need(root, "surfaces", "");
        if (!list.IsSequence() || list.size() == 0) fail(list, "surfaces", "expected a non-empty list of surfaces");
        for (std::size_t i = 0; i < list.size(); ++i) s.surfaces.push_back(surface(list[i], i, s));

        try {
            validate_scene(s);
        } catch (const InputError& e) {
            throw InputError(located(file_, 0, e.what()));
        }
        return s;
    }

private:
    std::string file_;
    std::string text_;   // the file's, for the lines of empty values (yaml_line)

    int line(const YAML::Node& n) const { return yaml_line(n, text_); }
    static bool has(const YAML::Node& map, const char* key) { return map[key].IsDefined(); }

    [[noreturn]] void fail(const YAML::Node& at, const std::string& key, const std::string& what) const {
        throw InputError(located(file_, line(at), "key '" + key + "': " + what));
    }

    void check_keys(const YAML::Node& map, const std::string& path, std::initializer_list<const char*> allowed) const {
        if (!map.IsMap()) fail(map, path, "expected a mapping");
        for (const auto& kv : map) {
            const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "?";
            bool known = false;
            for (const char* a : allowed) known = known || key == a;
            // An empty value's null node is marked at the next token, often the next line: say so at the key.
            if (known && kv.second.IsNull()) fail(kv.first, join(path, key), "has no value");
            if (known) continue;
            fail(kv.first, join(path, key), "unknown key (expected one of: " + joined(allowed) + ")");
        }
    }

    YAML::Node need(const YAML::Node& map, const char* key, const std::string& path) const {
        const YAML::Node n = map[key];
        if (!n.IsDefined()) fail(map, join(path, key), "missing");
        return n;
    }

    double number(const YAML::Node& n, const std::string& key) const {
        double v = 0.0;
        try {
            if (!n.IsScalar()) throw YAML::Exception(n.Mark(), "not a scalar");
            v = n.as<double>();
        } catch (const YAML::Exception&) {
            fail(n, key, "expected a number");
        }
        if (!std::isfinite(v)) fail(n, key, "must be finite");
        return v;
    }
    double number(const YAML::Node& n, const std::string& key, double lo, double hi) const {
        const double v = number(n, key);
        if (v < lo || v > hi)
            fail(n, key, "must lie in [" + message_number(lo) + ", " + message_number(hi) + "], got " + message_number(v));
        return v;
    }
    double positive(const YAML::Node& n, const std::string& key) const {
        const double v = number(n, key);
        if (!(v > 0.0)) fail(n, key, "must be > 0, got " + message_number(v));
        return v;
    }
    int integer(const YAML::Node& n, const std::string& key, long long lo, long long hi) const {
        long long v = 0;
        try {
            if (!n.IsScalar()) throw YAML::Exception(n.Mark(), "not a scalar");
            v = n.as<long long>();
        } catch (const YAML::Exception&) {
            fail(n, key, "expected an integer");
        }
        if (v < lo || v > hi) fail(n, key, "must lie in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + std::to_string(v));
        return static_cast<int>(v);
    }
    std::uint64_t seed(const YAML::Node& n, const std::string& key) const {
        if (n.IsScalar() && !n.Scalar().empty() && n.Scalar()[0] == '-') fail(n, key, "expected a non-negative integer");
        try {
            if (!n.IsScalar()) throw YAML::Exception(n.Mark(), "not a scalar");
            return n.as<std::uint64_t>();
        } catch (const YAML::Exception&) {
            fail(n, key, "expected a non-negative integer");
        }
    }
    std::string text(const YAML::Node& n, const std::string& key) const {
        if (!n.IsScalar()) fail(n, key, "expected a string");
        // A newline or another control character would break the one-line messages and the
        // report lines that quote the name.
        if (std::any_of(n.Scalar().begin(), n.Scalar().end(), [](char c) { return std::iscntrl(static_cast<unsigned char>(c)) != 0; }))
            fail(n, key, "expected a string without control characters (a newline, a tab)");
        return n.Scalar();
    }
    Vec2 vec2(const YAML::Node& n, const std::string& key) const {
        if (!n.IsSequence() || n.size() != 2) fail(n, key, "expected a list [x, y]");
        return {number(n[0], key + "[0]"), number(n[1], key + "[1]")};
    }
    // `min_may_be_zero`: a lens type's depth range, whose min the calibration XML may give as 0
    // (read_calibration_xml), so that a scene.json written from such a camera reads back.
    std::array<double, 2> range(const YAML::Node& n, const std::string& key, bool min_may_be_zero = false) const {
        if (!n.IsSequence() || n.size() != 2) fail(n, key, "expected a list [min, max]");
        double lo = 0;
        if (min_may_be_zero) {
            lo = number(n[0], key + "[0]");
            if (!(lo >= 0.0)) fail(n[0], key + "[0]", "must be >= 0, got " + message_number(lo));
        } else {
            lo = positive(n[0], key + "[0]");
        }
        const std::array<double, 2> r{lo, positive(n[1], key + "[1]")};
        if (!(r[0] < r[1])) fail(n, key, "min must be below max");
        return r;
    }
    template <typename Enum>
    Enum choice(const YAML::Node& n, const std::string& key, std::initializer_list<std::pair<const char*, Enum>> options) const {
        const std::string v = text(n, key);
        std::string list;
        for (const auto& [name, value] : options) {
            if (v == name) return value;
            list += std::string(list.empty() ? "" : ", ") + name;
        }
        fail(n, key, "'" + v + "' is not one of: " + list);
    }

    SyntheticMla camera(const YAML::Node& n, const std::string& path) const {
        check_keys(n, path, {"diameter_px", "rotation_rad", "offset_px", "lens_border_px", "tcp_virtual_depth",
                             "type0_lattice", "depth_ranges"});
        SyntheticMla m;
        m.diameter_px = number(need(n, "diameter_px", path), join(path, "diameter_px"), 2.0, 10000.0);
        // Beyond a few turns sin and cos lose the precision the lens centres need (as in the XML reader).
        if (has(n, "rotation_rad")) m.rotation_rad = number(n["rotation_rad"], join(path, "rotation_rad"), -100.0, 100.0);
        if (has(n, "offset_px")) m.offset_px = vec2(n["offset_px"], join(path, "offset_px"));
        if (has(n, "lens_border_px")) {
            m.lens_border_px = number(n["lens_border_px"], join(path, "lens_border_px"), 0.0, m.diameter_px / 2.0);
            if (m.lens_border_px >= m.diameter_px / 2.0) fail(n["lens_border_px"], join(path, "lens_border_px"), "must be below diameter/2");
        }
        if (has(n, "tcp_virtual_depth")) m.tcp_virtual_depth = number(n["tcp_virtual_depth"], join(path, "tcp_virtual_depth"), 0.0, 1e6);
        if (has(n, "type0_lattice")) {
            const YAML::Node t = n["type0_lattice"];
            const std::string key = join(path, "type0_lattice");
            if (!t.IsSequence() || t.size() != 2) fail(t, key, "expected a lattice point [a, b]");
            m.type0_lattice = {integer(t[0], key + "[0]", -1000, 1000), integer(t[1], key + "[1]", -1000, 1000)};
        }
        if (has(n, "depth_ranges")) {
            const YAML::Node r = n["depth_ranges"];
            const std::string key = join(path, "depth_ranges");
            if (!r.IsSequence() || r.size() != 3) fail(r, key, "expected 3 ranges [min, max], one per lens type");
            for (std::size_t k = 0; k < 3; ++k) m.depth_ranges[k] = range(r[k], key + "[" + std::to_string(k) + "]");
        }
        return m;
    }

    Calibration calibration(const YAML::Node& n, const std::string& path) const {
        check_keys(n, path, {"offset_px", "diameter_px", "rotation_rad", "lens_border_px", "tcp_virtual_depth",
                             "lens_base_x", "lens_base_y", "sub_grid_base", "lens_types"});
        Calibration c;
        c.offset_px = vec2(need(n, "offset_px", path), join(path, "offset_px"));
        c.diameter_px = number(need(n, "diameter_px", path), join(path, "diameter_px"), 2.0, 10000.0);
        c.rotation_rad = number(need(n, "rotation_rad", path), join(path, "rotation_rad"), -100.0, 100.0);
        // The ranges of the camera block and of the XML reader: render writes this calibration as
        // calibration.xml, which run and depth must be able to read back.
        const YAML::Node border = need(n, "lens_border_px", path);
        c.lens_border_px = number(border, join(path, "lens_border_px"), 0.0, c.diameter_px / 2.0);
        if (c.lens_border_px >= c.diameter_px / 2.0) fail(border, join(path, "lens_border_px"), "must be below diameter/2");
        if (has(n, "tcp_virtual_depth"))
            c.tcp_virtual_depth = number(n["tcp_virtual_depth"], join(path, "tcp_virtual_depth"), 0.0, 1e6);
        c.lens_base_x = vec2(need(n, "lens_base_x", path), join(path, "lens_base_x"));
        c.lens_base_y = vec2(need(n, "lens_base_y", path), join(path, "lens_base_y"));
        if (has(n, "sub_grid_base")) c.sub_grid_base = vec2(n["sub_grid_base"], join(path, "sub_grid_base"));
        const YAML::Node types = need(n, "lens_types", path);
        const std::string key = join(path, "lens_types");
        if (!types.IsSequence() || types.size() != 3) fail(types, key, "expected 3 lens types");
        for (std::size_t k = 0; k < 3; ++k) {
            const std::string tp = key + "[" + std::to_string(k) + "]";
            check_keys(types[k], tp, {"offset", "depth_range"});
            c.lens_types[k].offset = vec2(need(types[k], "offset", tp), join(tp, "offset"));
            const auto r = range(need(types[k], "depth_range", tp), join(tp, "depth_range"), /*min_may_be_zero=*/true);
            c.lens_types[k].depth_min = r[0];
            c.lens_types[k].depth_max = r[1];
        }
        return c;
    }

    SurfaceBounds bounds(const YAML::Node& n, const std::string& path) const {
        SurfaceBounds b;
        if (!n.IsMap()) fail(n, path, "expected a mapping");
        b.kind = choice<BoundsKind>(need(n, "kind", path), join(path, "kind"),
                                    {{"none", BoundsKind::none}, {"rectangle", BoundsKind::rectangle}, {"disc", BoundsKind::disc}});
        switch (b.kind) {
            case BoundsKind::none: check_keys(n, path, {"kind"}); break;
            case BoundsKind::rectangle:
                check_keys(n, path, {"kind", "min_px", "max_px"});
                b.min_px = vec2(need(n, "min_px", path), join(path, "min_px"));
                b.max_px = vec2(need(n, "max_px", path), join(path, "max_px"));
                if (!(b.min_px.x < b.max_px.x && b.min_px.y < b.max_px.y)) fail(n["max_px"], join(path, "max_px"), "must exceed min_px in x and y");
                break;
            case BoundsKind::disc:
                check_keys(n, path, {"kind", "centre_px", "radius_px"});
                b.centre_px = vec2(need(n, "centre_px", path), join(path, "centre_px"));
                b.radius_px = positive(need(n, "radius_px", path), join(path, "radius_px"));
                break;
        }
        return b;
    }

    SurfaceTexture texture(const YAML::Node& n, const std::string& path, double v0, std::uint64_t default_seed) const {
        SurfaceTexture t;
        t.seed = default_seed;
        t.scale_px = kTextureCellPerVirtualDepth * v0;
        if (!n.IsMap()) fail(n, path, "expected a mapping");
        if (has(n, "kind"))
            t.kind = choice<TextureKind>(n["kind"], join(path, "kind"), {{"noise", TextureKind::noise}, {"dot", TextureKind::dot}});
        if (t.kind == TextureKind::noise) {
            check_keys(n, path, {"kind", "seed", "mean", "contrast", "scale_px", "octaves"});
            if (has(n, "scale_px")) t.scale_px = number(n["scale_px"], join(path, "scale_px"), 0.01, 1e6);
            if (has(n, "octaves")) t.octaves = integer(n["octaves"], join(path, "octaves"), 1, 12);
        } else {
            check_keys(n, path, {"kind", "seed", "mean", "contrast", "dot_centre_px", "dot_radius_px"});
            t.dot_centre_px = vec2(need(n, "dot_centre_px", path), join(path, "dot_centre_px"));
            t.dot_radius_px = positive(need(n, "dot_radius_px", path), join(path, "dot_radius_px"));
        }
        if (has(n, "seed")) t.seed = seed(n["seed"], join(path, "seed"));
        if (has(n, "mean")) t.mean = number(n["mean"], join(path, "mean"), 0.0, 1.0);
        if (has(n, "contrast")) t.contrast = number(n["contrast"], join(path, "contrast"), 0.0, 1.0);
        return t;
    }

    SceneSurface surface(const YAML::Node& n, std::size_t index, const SceneDescription& scene) const {
        const std::string path = "surfaces[" + std::to_string(index) + "]";
        check_keys(n, path, {"name", "kind", "virtual_depth", "gradient_per_px", "reference_px", "bounds", "texture"});
        SceneSurface s;
        s.name = has(n, "name") ? text(n["name"], join(path, "name")) : "surface" + std::to_string(index);
        if (has(n, "kind"))
            s.kind = choice<SurfaceKind>(n["kind"], join(path, "kind"), {{"plane", SurfaceKind::plane}, {"slanted", SurfaceKind::slanted}});
        s.virtual_depth = number(need(n, "virtual_depth", path), join(path, "virtual_depth"), 0.05, 1000.0);
        if (s.kind == SurfaceKind::slanted) {
            s.gradient_per_px = vec2(need(n, "gradient_per_px", path), join(path, "gradient_per_px"));
            s.reference_px = has(n, "reference_px") ? vec2(n["reference_px"], join(path, "reference_px"))
                                                    : Vec2{(scene.width_px - 1) / 2.0, (scene.height_px - 1) / 2.0};
        } else {
            for (const char* key : {"gradient_per_px", "reference_px"})
                if (has(n, key)) fail(n[key], join(path, key), "only for kind slanted");
        }
        if (has(n, "bounds")) s.bounds = bounds(n["bounds"], join(path, "bounds"));
        const std::uint64_t default_seed = index + 1;
        if (has(n, "texture")) {
            s.texture = texture(n["texture"], join(path, "texture"), s.virtual_depth, default_seed);
        } else {
            s.texture = noise_texture(default_seed, s.virtual_depth);
        }
        return s;
    }
};

}  // namespace

std::vector<std::string> builtin_scene_names() {
    std::vector<std::string> names;
    for (const auto& [name, factory] : kBuiltinScenes) names.emplace_back(name);
    return names;
}

SceneDescription builtin_scene(const std::string& name) {
    for (const auto& [candidate, factory] : kBuiltinScenes)
        if (name == candidate) return factory();
    throw InputError("unknown built-in scene '" + name + "' (valid: " + joined(builtin_scene_names()) + ")");
}

SceneDescription read_scene_yaml(const std::string& path) {
    std::string text = read_yaml_input(path, "scene file");
    const YAML::Node root = load_yaml_text(text, path, "scene file");
    return SceneYamlReader(path, std::move(text)).read(root);
}

}  // namespace plensim
