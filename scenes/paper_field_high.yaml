# paper_field with every field source at the high end of its cited range (docs/field-model.md,
# "paper_field: the cited magnitudes": the low and high columns), for issue 15's bracket of
# Proposed / data zone. Everything not in that table is paper_field's. Generated from
# scenes/paper_field.yaml by the values of that table; measured on seeds 1-5, 300 frames.
name: paper_field_high
frames: 300                # 10 s at 30 fps: one full orbit
camera:
  width: 1440
  height: 1440
  fps: 30
  hfov_deg: 70
  distortion: [-0.05, 0.01, 0, 0, 0]
  readout_s: 0.033           # high end: Phantom 4 Pro
  calibration_error:         # the user's calibration, drawn once per flight
    focal_rel_sd: 0.05
    aspect_rel_sd: 0.02
    principal_point_px_sd: 30
    k1_sd: 0.03
    k2_sd: 0.015
lighting:
  sun_direction: [0.4, 0.25, -1.0]
  sun_intensity: 0.8
  ambient: 0.35
  shadows: true
  code_specular: 0.08       # high end
  code_roughness: 0.08
ground:
  half_extent_m: 30
  texture: concrete
  texture_tile_m: 2
sensor:
  enabled: true
  exposure_s: 0.004          # replaced by auto exposure (one value per flight, from the light)
  auto_exposure: true
  motion_blur_subframes: 3
  noise_sigma: 0.0           # the raw-space model below replaces the sRGB noise
  raw_shot_noise: 0.012     # Brooks et al. 2019: their high end
  raw_read_noise: 2.2e-4    # on their read-vs-shot line
  gain: 1.0
  exposure_jitter: 0.03
  vignetting: 0.15
  jpeg_quality: 0
  focus_distance_m: 10      # high end: focused far, near codes blurred
  f_number: 1.7
  pixel_pitch_um: 6.7        # 1/1.3" sensor (9.7 mm) over 1440 columns: f = 6.9 mm
  video_codec: h264          # the estimator reads the decoded video
  video_bitrate_mbps: 12     # high end: Mavic Air 2 OcuSync 2.0
  video_gop_frames: 30
survey:                      # how the site was built and measured, drawn once per flight
  ground_position_sd_m: 0.02
  ground_height_sd_m: 0.005
  ground_yaw_sd_deg: 2.5
  ground_tilt_sd_deg: 1.0
  print_scale_sd: 0.02
  inventory_position_sd_m: 0.03
code_sheets:                 # curled sheets, drawn per code and flight
  bend_deg: 9
  bend_sd_deg: 2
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
    vibration_deg: 0.05      # residual behind a gimbal, high end
    vibration_hz: 100
    speed_noise: 0.4
    altitude_noise_m: 0.5      # GNSS hover accuracy
