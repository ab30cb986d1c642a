# Pixel noise x motion blur on paper_yard: 4 x 2 cells x 25 trials = 200 trials. Each trial
# renders 12 frames over the whole orbit (fps lowered to 1.2) at 1080 x 1080, so the sweep
# finishes in minutes. The yard layout and flight are fixed (layout_seed 3, the one the
# ablation uses: some other seeds cannot place the ten loads); every trial draws its own
# sensor noise and exposure jitter from its seed.
name: noise_blur
seed: 1
scene: scenes/paper_yard.yaml
trials_per_cell: 25
scene_overrides:
  layout_seed: 3
  camera.width: 1080
  camera.height: 1080
  camera.fps: 1.2
  frames: 12
grid:
  sensor.noise_sigma: [1, 4, 8, 12]
  sensor.motion_blur_subframes: [1, 4]
estimator:
  segmenter: classical
  keypoints: [datazone]
  pnp: [epnp, ippe]
