# Pixel noise x motion blur x distance on paper_yard, the paper's method beside the bench's
# best (docs/design/best-estimator.md): 2 x 2 x 2 cells x 3 trials = 24 trials, each rendering 12
# frames at 1080 x 1080 over a quarter orbit (as sweeps/noise_blur.yaml). Distance: the drone
# flies at 1.3 m (the paper's) or 1.9 m altitude, which puts the ground code 1.5-2.1 m away
# instead of 1.0-1.6 m and the inventory codes ~10% further. Layout fixed (layout_seed 3).
name: noise_blur_distance
seed: 1
scene: scenes/paper_yard.yaml
trials_per_cell: 3
scene_overrides:
  layout_seed: 3
  camera.width: 1080
  camera.height: 1080
  camera.fps: 4.8
  frames: 12
  trajectory.sweep_deg: 90
  trajectory.duration_s: 2.5
grid:
  sensor.noise_sigma: [2, 8]
  sensor.motion_blur_subframes: [1, 4]
  trajectory.altitude_m: [1.3, 1.9]
estimator:
  segmenter: classical
  keypoints: [datazone]
  pnp: [ippe]
  methods: [paper, best]
