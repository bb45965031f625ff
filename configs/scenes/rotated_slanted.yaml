# Example scene: rotated lattice with a non-integer pitch, a slanted background and a
# rectangular box in front of it. Lateral coordinates are virtual-space sensor pixels (x right, y down).
name: rotated_slanted
width_px: 400
height_px: 300
seed: 11
camera:
  diameter_px: 27.5
  rotation_rad: 0.3
  offset_px: [2.5, -4.0]
  lens_border_px: 1.0
  type0_lattice: [0, 1]
surfaces:
  - name: background
    kind: slanted
    virtual_depth: 2.5          # v at reference_px
    reference_px: [199.5, 149.5]
    gradient_per_px: [0.003, 0.001]
  - name: box
    virtual_depth: 5.0
    bounds: {kind: rectangle, min_px: [60, 60], max_px: [200, 220]}
