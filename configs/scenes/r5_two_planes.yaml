# Example scene for the synthetic camera (docs/synthetic-camera.md).
# R5-like camera, a textured background and one nearer disc that occludes it.
name: r5_two_planes
width_px: 512
height_px: 512
seed: 7
supersampling: 16
noise_sigma_dn: 1.0
exposure_dn: 230
blur_gain_px: 2.5
vignetting: 0.35
camera:
  diameter_px: 23.213624954224
  rotation_rad: 1.5707963267948966
  offset_px: [13.100938434498, -20.346443871728]   # XML frame (y up)
  lens_border_px: 1.0
  tcp_virtual_depth: 2.207478046417
  type0_lattice: [0, 0]
  depth_ranges: [[1.0, 3.2], [2.6, 4.2], [3.5, 100.0]]
focus_virtual_depth: [2.1, 3.4, 5.75]
surfaces:
  - name: background
    kind: plane
    virtual_depth: 2.4
  - name: disc
    kind: plane
    virtual_depth: 4.5
    bounds: {kind: disc, centre_px: [256, 256], radius_px: 130}
    texture: {kind: noise, seed: 3, scale_px: 22, octaves: 3, mean: 0.5, contrast: 0.8}
