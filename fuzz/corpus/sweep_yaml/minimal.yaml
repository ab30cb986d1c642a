name: minimal
scene: scenes/test_small.yaml
grid:
  sensor.noise_sigma: [1, 2]
