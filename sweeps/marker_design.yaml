# Which code to print for a flight distance (issue #17): QR version x error-correction level x
# printed side x flight altitude, in the field world (scenes/paper_field.yaml: every error source
# of a real camera, print and flight on at its cited typical value). The ground code and the
# inventory codes are printed alike in each cell (one axis sets both). Rows carry the decode
# rate (whole, facing codes in view that the front half read) beside the error.
# 4 x 2 x 3 x 3 = 72 cells, one trial each (each trial has 50 codes in 12 frames), the paper's
# method (data zone, EPnP) alone (`best`'s self-calibration would make a trial ~7x longer).
# 12 frames at paper_field's 1440 x 1440 over a quarter orbit (as sweeps/noise_blur.yaml); the
# H.264 bitrate is scaled by 4.8 / 30 fps so each frame gets the bits it gets in the 30 fps flight.
# Version 2 is not in the grid: at level H it cannot hold the 22-character ground payload
# (2-Q can; docs/reference/scene-format.md). Wall time: docs/results/marker_design.md.
name: marker_design
seed: 17
scene: scenes/paper_field.yaml
trials_per_cell: 1
scene_overrides:
  layout_seed: 3
  camera.fps: 4.8
  frames: 12
  trajectory.sweep_deg: 90
  trajectory.duration_s: 2.5
  sensor.video_bitrate_mbps: 2.56
grid:
  "ground_codes.0.version, inventory.version": [3, 4, 6, 10]
  "ground_codes.0.ec_level, inventory.ec_level": [M, H]
  "ground_codes.0.side_m, inventory.code_side_m": [0.1, 0.15, 0.2]
  trajectory.altitude_m: [1.3, 1.9, 2.5]
estimator:
  segmenter: classical
  keypoints: [datazone]
  pnp: [epnp]
  methods: [paper]
