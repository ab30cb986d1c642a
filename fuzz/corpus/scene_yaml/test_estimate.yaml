# A small scene for the estimator's tests: test_small at 960 x 960, where its codes decode (70-100 px).
name: test_estimate
layout_seed: 5
frames: 12
camera:
  width: 960
  height: 960
  fps: 30
  hfov_deg: 60
sensor:
  enabled: true
  exposure_s: 0.004
  motion_blur_subframes: 1
  noise_sigma: 1.0
ground_codes:
  - position: [0, 0, 0]
    side_m: 0.2
objects:
  - id: BOX1
    asset: carton
    size_m: [0.6, 0.6, 0.5]
    position: [1.2, 0.0, 0.0]
    yaw_deg: 180              # +x face towards the origin
    codes:
      - item: "BOX-1"
        face: "+x"
        side_m: 0.2
  - id: BOX2
    asset: carton
    size_m: [0.6, 0.6, 0.5]
    position: [1.1, 0.8, 0.0]
    yaw_deg: 216
    codes:
      - item: "BOX-2"
        face: "+x"
        side_m: 0.2
inventory:
  count: 1
  codes: 1
  assets: [carton]
  region: {shape: rect, x: [1.0, 1.4], y: [-1.2, -0.8]}
  width_range_m: [0.5, 0.6]
  depth_range_m: [0.5, 0.6]
  height_range_m: [0.4, 0.5]
  yaw_range_deg: [-5, 5]
  face_towards: [0, 0]
  face: "+x"
  item_prefix: "GEN-"
trajectory:
  type: line
  from: [-0.9, -0.3, 1.2]
  to: [-0.9, 0.3, 1.2]
  duration_s: 0.4
  look_at: [0.9, 0.0, 0.2]
