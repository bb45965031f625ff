#pragma once
// MLA geometry (pre-processing, Table 1 BS1pp/BS2pp): lens centres, lens types,
// the lens each pixel belongs to, and the valid mask of Eq. 12.
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "kernels/calibration.h"
#include "kernels/plane.h"
#include "kernels/vec2.h"

namespace plensim {

// Lattice point in the canonical basis e1 (angle = rotation), e2 (rotation + 60 deg), y-up frame.
struct LatticeCoord {
    int a = 0;
    int b = 0;
    bool operator==(const LatticeCoord&) const = default;
};

struct MicroLens {
    LatticeCoord lattice;   // canonical coordinates
    int i = 0;              // index along lens_base_x's lattice direction
    int j = 0;              // index along lens_base_y's lattice direction
    Vec2 centre_px;         // image frame (x right, y down)
    int type = 0;           // 0..2
};

class LensLattice {
public:
    // Throws InputError if the calibration's bases or type offsets are not lattice directions/points.
    // Errors name calibration.source (file and line of the offending element).
    LensLattice(const Calibration& calibration, int image_width, int image_height);

    [[nodiscard]] double diameter_px() const { return diameter_; }
    [[nodiscard]] Vec2 origin_px() const { return origin_; }                 // lens (0,0), image frame
    [[nodiscard]] Vec2 axis_image(int k) const;                             // unit lattice direction k*60 deg, image frame
    [[nodiscard]] Vec2 to_image_offset(LatticeCoord c) const;               // lattice vector -> px, image frame
    [[nodiscard]] Vec2 centre_px(LatticeCoord c) const { return origin_ + to_image_offset(c); }
    [[nodiscard]] LatticeCoord nearest_lens(Vec2 pixel) const;              // image frame
    [[nodiscard]] int type_of(LatticeCoord c) const;                        // 3-colouring
    [[nodiscard]] std::array<int, 2> index_of(LatticeCoord c) const;        // (i, j)
    [[nodiscard]] LatticeCoord snap_lens_units(Vec2 xml_frame_lens_units, double tolerance, bool& ok) const;
    // Whether the calibration gave its bases in the lattice's own frame, unturned by the rotation
    // (docs/calibration.md, "Index axes").
    [[nodiscard]] bool bases_unturned() const { return bases_unturned_; }

private:
    double diameter_;
    double rotation_;
    Vec2 origin_;
    Vec2 e1_;   // canonical axes, y-up frame, unit length
    Vec2 e2_;
    // axis_image(0) and axis_image(1), which to_image_offset takes for every lens it places: its
    // sin and cos were most of `plensim check`'s time on a 70001 x 23 frame.
    Vec2 image_axis0_, image_axis1_;
    bool bases_unturned_ = false;
    int axis_i_ = 0;   // lattice direction index (0..5) of lens_base_x
    int axis_j_ = 1;   // lattice direction index (0..5) of lens_base_y
    std::array<int, 3> type_of_class_{0, 1, 2};
};

struct MlaGeometry {
    int width = 0;
    int height = 0;
    double diameter_px = 0.0;
    double lens_border_px = 0.0;
    double valid_radius_px = 0.0;      // |r_L - b_mu| of Eq. 12
    std::vector<MicroLens> lenses;     // every lens that owns at least one pixel
    Plane<std::int32_t> lens_of_pixel; // index into lenses (every pixel belongs to its nearest lens)
    Plane<std::uint8_t> valid;         // Eq. 12 mask
    // Lookup from canonical lattice coordinates to a lens index (-1 when outside the image).
    int lattice_a_min = 0, lattice_b_min = 0, lattice_a_span = 0, lattice_b_span = 0;
    std::vector<std::int32_t> lens_at_lattice;
    [[nodiscard]] int lens_index(LatticeCoord c) const;
    [[nodiscard]] std::size_t valid_pixel_count() const;
};

MlaGeometry compute_mla_geometry(const LensLattice& lattice, const Calibration& calibration, int width, int height);

}  // namespace plensim
