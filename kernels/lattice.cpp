#include "kernels/lattice.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <tuple>

#include "kernels/errors.h"
#include "kernels/positive_mod.h"

namespace plensim {
namespace {

constexpr double kSixtyDeg = std::numbers::pi / 3.0;
// Canonical lattice directions k*60 deg as (a, b) coefficients of e1, e2.
constexpr LatticeCoord kDirections[6] = {{1, 0}, {0, 1}, {-1, 1}, {-1, 0}, {0, -1}, {1, -1}};
// Bases further than this from a lattice direction are rejected.
constexpr double kBaseAngleToleranceRad = 10.0 * std::numbers::pi / 180.0;
constexpr double kBaseLengthTolerance = 0.1;   // lens units
constexpr double kTypeOffsetTolerance = 0.25;  // lens units

}  // namespace

LensLattice::LensLattice(const Calibration& c, int width, int height)
    : diameter_(c.diameter_px), rotation_(c.rotation_rad),
      origin_{(width - 1) / 2.0 + c.offset_px.x, (height - 1) / 2.0 - c.offset_px.y},
      e1_{std::cos(c.rotation_rad), std::sin(c.rotation_rad)},
      e2_{std::cos(c.rotation_rad + kSixtyDeg), std::sin(c.rotation_rad + kSixtyDeg)} {
    const std::string& name = c.source.file;
    if (!(diameter_ >= 2.0)) throw InputError(located(name, 0, "diameter must be >= 2 px"));
    image_axis0_ = axis_image(0);
    image_axis1_ = axis_image(1);
    // The lattice direction (0..5) that `base`, turned by `turn_rad`, points along, if it is within
    // the tolerance of one.
    const auto direction_of = [&](Vec2 base, const char* field, int line, double turn_rad) -> std::optional<int> {
        const double len = base.norm();
        if (std::abs(len - 1.0) > kBaseLengthTolerance)
            throw InputError(located(name, line, std::string(field) + " must have length 1 lens, got " + message_number(len)));
        const double steps = (std::atan2(base.y, base.x) + turn_rad - rotation_) / kSixtyDeg;
        const double nearest = std::round(steps);
        if (std::abs(steps - nearest) * kSixtyDeg > kBaseAngleToleranceRad) return std::nullopt;
        return positive_mod(static_cast<int>(nearest), 6);
    };
    // Files give the bases and the type offsets in the XML frame, turned by rotation (the R5 file:
    // rotation pi/2, lens_base_x (0, 1)), or in the lattice's own frame, unturned ((1, 0) and
    // (0.5, 0.866) whatever the rotation). The bases tell which: the turned reading when both fit
    // it (the only one for a rotation near a multiple of 60 deg, where both would), else the
    // unturned one, whose type offsets are then turned too (unless they fit only turned, below).
    std::optional<int> axis_i = direction_of(c.lens_base_x, "lens_base_x", c.source.lens_base_x_line, 0.0);
    std::optional<int> axis_j = direction_of(c.lens_base_y, "lens_base_y", c.source.lens_base_y_line, 0.0);
    double offsets_turn_rad = 0.0;
    if (!axis_i || !axis_j) {
        const std::optional<int> own_i = direction_of(c.lens_base_x, "lens_base_x", c.source.lens_base_x_line, rotation_);
        const std::optional<int> own_j = direction_of(c.lens_base_y, "lens_base_y", c.source.lens_base_y_line, rotation_);
        if (own_i && own_j) {
            axis_i = own_i;
            axis_j = own_j;
            offsets_turn_rad = rotation_;
            bases_unturned_ = true;
        }
    }
    for (const auto& [axis, field, line] : {std::tuple{axis_i, "lens_base_x", c.source.lens_base_x_line},
                                            std::tuple{axis_j, "lens_base_y", c.source.lens_base_y_line}})
        if (!axis)
            throw InputError(located(name, line, std::string(field) + " is not a direction of the lattice given by rotation, " +
                                                     "turned by it or not (within " +
                                                     message_number(kBaseAngleToleranceRad * 180.0 / std::numbers::pi) + " degrees)"));
    axis_i_ = *axis_i;
    axis_j_ = *axis_j;
    if (positive_mod(axis_i_ - axis_j_, 3) == 0)
        throw InputError(located(name, c.source.lens_base_y_line, "lens_base_x and lens_base_y are parallel lattice directions"));

    // Lens type k is the colour class of the lattice point at lens_types[k].offset, read as the
    // bases are, or, when the three are not all lattice points that way, the other way (a file
    // whose bases and offsets were written in different frames).
    const auto turned_by = [](Vec2 v, double turn_rad) {
        return Vec2{v.x * std::cos(turn_rad) - v.y * std::sin(turn_rad), v.x * std::sin(turn_rad) + v.y * std::cos(turn_rad)};
    };
    const auto all_lattice_points = [&](double turn_rad) {
        bool all = true;
        for (const LensTypeCalibration& t : c.lens_types) {
            bool ok = false;
            (void)snap_lens_units(turned_by(t.offset, turn_rad), kTypeOffsetTolerance, ok);
            all = all && ok;
        }
        return all;
    };
    if (!all_lattice_points(offsets_turn_rad) && all_lattice_points(rotation_ - offsets_turn_rad)) offsets_turn_rad = rotation_ - offsets_turn_rad;
    std::array<bool, 3> class_taken{false, false, false};
    for (int k = 0; k < 3; ++k) {
        bool ok = false;
        const LatticeCoord p = snap_lens_units(turned_by(c.lens_types[static_cast<std::size_t>(k)].offset, offsets_turn_rad), kTypeOffsetTolerance, ok);
        if (!ok)
            throw InputError(located(name, c.source.lens_type_line[static_cast<std::size_t>(k)],
                                     "lens_type id=" + std::to_string(k) + " offset is not a lattice point"));
        const int cls = positive_mod(p.a - p.b, 3);
        if (class_taken[static_cast<std::size_t>(cls)])
            throw InputError(located(name, c.source.lens_type_line[static_cast<std::size_t>(k)],
                                     "lens_type offsets do not form a 3-colouring (two types share a class)"));
        class_taken[static_cast<std::size_t>(cls)] = true;
        type_of_class_[static_cast<std::size_t>(cls)] = k;
    }
}

Vec2 LensLattice::axis_image(int k) const {
    const double angle = rotation_ + k * kSixtyDeg;
    return {std::cos(angle), -std::sin(angle)};   // y up -> image y down
}

Vec2 LensLattice::to_image_offset(LatticeCoord c) const {
    return (image_axis0_ * c.a + image_axis1_ * c.b) * diameter_;
}

LatticeCoord LensLattice::snap_lens_units(Vec2 v, double tolerance, bool& ok) const {
    // Solve v = a e1 + b e2 in the y-up frame, then take the nearest lattice point.
    const Vec2 e1 = e1_;
    const Vec2 e2 = e2_;
    const double det = e1.x * e2.y - e1.y * e2.x;
    const double af = (v.x * e2.y - v.y * e2.x) / det;
    const double bf = (e1.x * v.y - e1.y * v.x) / det;
    LatticeCoord best{};
    double best_d = 1e300;
    for (int da = 0; da <= 1; ++da)
        for (int db = 0; db <= 1; ++db) {
            const LatticeCoord cand{static_cast<int>(std::floor(af)) + da, static_cast<int>(std::floor(bf)) + db};
            const Vec2 p = e1 * cand.a + e2 * cand.b;
            const double d = (p - v).norm();
            if (d < best_d) {
                best_d = d;
                best = cand;
            }
        }
    ok = best_d <= tolerance;
    return best;
}

LatticeCoord LensLattice::nearest_lens(Vec2 pixel) const {
    const Vec2 rel = pixel - origin_;
    bool ok = false;
    return snap_lens_units(Vec2{rel.x, -rel.y} * (1.0 / diameter_), 1e300, ok);
}

int LensLattice::type_of(LatticeCoord c) const {
    return type_of_class_[static_cast<std::size_t>(positive_mod(c.a - c.b, 3))];
}

std::array<int, 2> LensLattice::index_of(LatticeCoord c) const {
    // c = i * dir(axis_i) + j * dir(axis_j); the two directions span the lattice with det +-1.
    const LatticeCoord u = kDirections[axis_i_];
    const LatticeCoord w = kDirections[axis_j_];
    const int det = u.a * w.b - u.b * w.a;
    return {(c.a * w.b - c.b * w.a) / det, (u.a * c.b - u.b * c.a) / det};
}

int MlaGeometry::lens_index(LatticeCoord c) const {
    const int ia = c.a - lattice_a_min;
    const int ib = c.b - lattice_b_min;
    if (ia < 0 || ib < 0 || ia >= lattice_a_span || ib >= lattice_b_span) return -1;
    return lens_at_lattice[static_cast<std::size_t>(ib) * lattice_a_span + ia];
}

std::size_t MlaGeometry::valid_pixel_count() const {
    return static_cast<std::size_t>(std::count(valid.data.begin(), valid.data.end(), std::uint8_t{1}));
}

namespace {

// Lens index and valid flag of every pixel from its nearest cell and squared distance.
void finish_pixels(const std::int32_t* __restrict cell, const double* __restrict d2, const std::int32_t* __restrict lens_at_cell,
                   double valid_r2, std::int32_t* __restrict lens, std::uint8_t* __restrict valid, std::size_t n) {
    for (std::size_t p = 0; p < n; ++p) {
        lens[p] = lens_at_cell[static_cast<std::size_t>(cell[p])];
        valid[p] = d2[p] <= valid_r2 ? 1 : 0;   // Eq. 12: |P - C| <= |r_L - b_mu|
    }
}

}  // namespace

MlaGeometry compute_mla_geometry(const LensLattice& lattice, const Calibration& calibration, int width, int height) {
    MlaGeometry g;
    g.width = width;
    g.height = height;
    g.diameter_px = lattice.diameter_px();
    g.lens_border_px = calibration.lens_border_px;
    g.valid_radius_px = std::abs(g.diameter_px / 2.0 - calibration.lens_border_px);   // Eq. 12: |r_L - b_mu|

    // Bounding box of lattice coordinates over the image corners (+1 lens margin).
    int amin = 1 << 30, amax = -(1 << 30), bmin = 1 << 30, bmax = -(1 << 30);
    for (const Vec2 corner : {Vec2{0, 0}, Vec2{width - 1.0, 0}, Vec2{0, height - 1.0}, Vec2{width - 1.0, height - 1.0}}) {
        const LatticeCoord c = lattice.nearest_lens(corner);
        amin = std::min(amin, c.a);
        amax = std::max(amax, c.a);
        bmin = std::min(bmin, c.b);
        bmax = std::max(bmax, c.b);
    }
    g.lattice_a_min = amin - 2;
    g.lattice_b_min = bmin - 2;
    g.lattice_a_span = amax - amin + 5;
    g.lattice_b_span = bmax - bmin + 5;
    const std::size_t span_cells = static_cast<std::size_t>(g.lattice_a_span) * g.lattice_b_span;
    std::vector<std::uint8_t> owns_pixel(span_cells, 0);   // a lens exists where its cell owns a pixel

    // Nearest lens per pixel: every lattice point claims the pixels of its bounding box that are
    // closer to it than to any lattice point seen before (one pass of squared distances; ties go to
    // the first lattice point in (b, a) order). A pixel's nearest lattice point is at most the Voronoi
    // circumradius d / sqrt(3) away, so a box of half-width reach >= d / sqrt(3) gives the same owner
    // and distance as any larger box (points further away can never win); +2 px of margin.
    // The two per-pixel buffers are per-thread scratch reused across frames (fresh pages are costly).
    thread_local std::vector<double> best_d2;
    thread_local std::vector<std::int32_t> pixel_cell;
    best_d2.assign(static_cast<std::size_t>(width) * height, 1e300);
    pixel_cell.assign(best_d2.size(), -1);
    const double reach = std::min(g.diameter_px, g.diameter_px / std::sqrt(3.0) + 2.0);
    for (int ib = 0; ib < g.lattice_b_span; ++ib)
        for (int ia = 0; ia < g.lattice_a_span; ++ia) {
            const Vec2 c = lattice.centre_px({ia + g.lattice_a_min, ib + g.lattice_b_min});
            const int x0 = std::max(0, static_cast<int>(std::floor(c.x - reach)));
            const int x1 = std::min(width - 1, static_cast<int>(std::ceil(c.x + reach)));
            const int y0 = std::max(0, static_cast<int>(std::floor(c.y - reach)));
            const int y1 = std::min(height - 1, static_cast<int>(std::ceil(c.y + reach)));
            const std::int32_t cell = ib * g.lattice_a_span + ia;
            for (int y = y0; y <= y1; ++y) {
                const double dy = y - c.y;
                const double dy2 = dy * dy;
                double* __restrict d2_row = &best_d2[static_cast<std::size_t>(y) * width];
                std::int32_t* __restrict cell_row = &pixel_cell[static_cast<std::size_t>(y) * width];
                for (int x = x0; x <= x1; ++x) {
                    const double dx = x - c.x;
                    const double d2 = dx * dx + dy2;   // same operations as dx*dx + dy*dy (no contraction)
                    const bool closer = d2 < d2_row[x];
                    d2_row[x] = closer ? d2 : d2_row[x];
                    cell_row[x] = closer ? cell : cell_row[x];
                }
            }
        }
    // A flag, not a count: repeated stores to one cell do not wait on each other as increments would.
    for (const std::int32_t cell : pixel_cell) owns_pixel[static_cast<std::size_t>(cell)] = 1;

    g.lens_at_lattice.assign(span_cells, -1);
    for (int ib = 0; ib < g.lattice_b_span; ++ib)
        for (int ia = 0; ia < g.lattice_a_span; ++ia) {
            const std::size_t cell = static_cast<std::size_t>(ib) * g.lattice_a_span + ia;
            if (!owns_pixel[cell]) continue;
            MicroLens lens;
            lens.lattice = {ia + g.lattice_a_min, ib + g.lattice_b_min};
            const auto ij = lattice.index_of(lens.lattice);
            lens.i = ij[0];
            lens.j = ij[1];
            lens.centre_px = lattice.centre_px(lens.lattice);
            lens.type = lattice.type_of(lens.lattice);
            g.lens_at_lattice[cell] = static_cast<std::int32_t>(g.lenses.size());
            g.lenses.push_back(lens);
        }

    g.lens_of_pixel = Plane<std::int32_t>(width, height, -1);
    g.valid = Plane<std::uint8_t>(width, height, 0);
    finish_pixels(pixel_cell.data(), best_d2.data(), g.lens_at_lattice.data(), g.valid_radius_px * g.valid_radius_px,
                  g.lens_of_pixel.data.data(), g.valid.data.data(), pixel_cell.size());
    return g;
}

}  // namespace plensim
