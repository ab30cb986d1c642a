# Pixel noise x motion blur on paper_yard: 4 x 2 cells x 25 trials = 200 trials. Each trial
# renders 12 frames at 1080 x 1080 over a quarter of the orbit (90 degrees in 2.5 s at 4.8 fps:
# 0.1 m between frames, so DBSCAN with eps 0.2 m finds clusters; with the same 12 frames spread
# over the whole orbit every code is seen about 3 times 0.4 m apart and gets `no_cluster`).
# The yard layout and flight are fixed (layout_seed 3, as in the ablation); every trial draws
# its own sensor noise and exposure jitter from its seed. About 17 of the 50 codes are in view.
name: noise_blur
seed: 1
scene: scenes/paper_yard.yaml
trials_per_cell: 25
scene_overrides:
  layout_seed: 3
  camera.width: 1080
  camera.height: 1080
  camera.fps: 4.8
  frames: 12
  trajectory.sweep_deg: 90
  trajectory.duration_s: 2.5
grid:
  sensor.noise_sigma: [1, 4, 8, 12]
  sensor.motion_blur_subframes: [1, 4]
estimator:
  segmenter: classical
  keypoints: [datazone]
  pnp: [epnp, ippe]
