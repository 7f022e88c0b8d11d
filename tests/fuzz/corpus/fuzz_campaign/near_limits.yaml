# 1000 tasks, block and quoted scalars, comments.
scenes:
- "../../../../scenes/paper.yaml"   # quoted
- '../../../../scenes/noisy_sensor.yaml'
seeds: {from: 0, count: 10}
grid:
  estimator.t1_px: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
  render.sensor.noise_sigma: [0, 0.5, 1, 1.5, 2]
set:
  name: |
    a block
    scalar
frames: >-
  0:70:35
detectors: harris
