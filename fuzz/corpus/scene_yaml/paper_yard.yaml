# The paper's setup (Yoon, Kim, Youn and Rhee, Appl. Sci. 2023): one ground code at the origin
# (0.2 m, version 3-H) and 50 inventory codes on stacked loads and cartons standing in a ring
# around it, like a yard without shelves. The drone orbits inside the ring and looks across the
# origin at the far side, so the ground code (lower part of the image) and the inventory codes
# on the faces turned towards it are in the same frames, 2.4-3.4 m away (>= 60 px per 0.2 m
# code with this 1440 x 1440, 70 degree camera). Schema: docs/reference/scene-format.md.
name: paper_yard
frames: 300                # 10 s at 30 fps: one full orbit
camera:
  width: 1440
  height: 1440
  fps: 30
  hfov_deg: 70
  distortion: [-0.05, 0.01, 0, 0, 0]
lighting:
  sun_direction: [0.4, 0.25, -1.0]
  sun_intensity: 0.8
  ambient: 0.35
  shadows: true
ground:
  half_extent_m: 30
  texture: concrete
  texture_tile_m: 2
sensor:
  enabled: true
  exposure_s: 0.004
  motion_blur_subframes: 3
  noise_sigma: 2.0
  gain: 1.0
  exposure_jitter: 0.03
  vignetting: 0.15
  jpeg_quality: 0
ground_codes:
  - id: G0
    code_id: "0"
    position: [0, 0, 0]
    yaw_deg: 0
    side_m: 0.2              # payload YS1:G:0:+0:+0:+0:0:200
inventory:
  count: 10                  # objects
  codes: 50                  # 5 codes per object, on the face turned towards the origin
  assets: [stacked_load, carton]
  region:
    shape: annulus
    centre: [0, 0]
    radius_m: [1.9, 2.5]
  min_gap_m: 0.15
  width_range_m: [0.5, 0.7]    # x extent (depth into the ring)
  depth_range_m: [0.7, 0.85]   # y extent: the width of the coded +x face
  height_range_m: [1.0, 1.45]
  yaw_range_deg: [-12, 12]     # around facing the origin
  face_towards: [0, 0]
  face: "+x"
  code_side_m: 0.2
  code_gap_m: 0.04
  item_prefix: "YARD-"
trajectory:
  type: orbit
  centre: [0, 0]
  radius_m: 0.8
  altitude_m: 1.3
  start_deg: 0
  sweep_deg: 360
  duration_s: 10
  look_across_m: 1.6         # aim at a point 1.6 m beyond the origin on the far side
  look_at_height_m: 0.0
  jitter:
    hover_wobble_m: 0.03
    wobble_hz: 0.4
    yaw_noise_deg: 1.5
