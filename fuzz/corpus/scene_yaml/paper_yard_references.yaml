# paper_yard (scenes/paper_yard.yaml) with more reference codes, for --all-references and
# --site-map (docs/design/best-estimator.md): three more ground codes on the floor near the origin and
# a fourth reference standing upright 1.3 m out, facing the origin, like a sign on a rack post.
# The upright one's payload cannot hold its orientation: a site map (the run's markers.json)
# gives its pose. Everything else is paper_yard's.
name: paper_yard_references
frames: 300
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
    side_m: 0.2
  - id: G1
    code_id: "1"
    position: [0.4, 0, 0]
    yaw_deg: 90
    side_m: 0.2
  - id: G2
    code_id: "2"
    position: [-0.2, 0.35, 0]
    yaw_deg: 200
    side_m: 0.2
  - id: G3
    code_id: "3"
    position: [-0.2, -0.35, 0]
    yaw_deg: 310
    side_m: 0.2
markers:
  - id: R1
    kind: ground
    payload: "YS1:G:R1:+1300:+0:+500:0:200"   # position only: upright, facing -x
    side_m: 0.2
    T_world_marker: [[0, 0, -1, 1.3], [-1, 0, 0, 0], [0, 1, 0, 0.5], [0, 0, 0, 1]]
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
