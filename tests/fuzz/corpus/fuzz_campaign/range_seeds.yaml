name: range
scenes:
  - ../../../../scenes/paper.yaml
seeds: {from: 11, count: 30}
grid:
  prior.source: [truth_noise, none]
  render.sensor.noise_sigma: [0, 2.5, 8]
set:
  prior.sigma: [10, 10, 10, 10, 10, 10]
  acquisition.enabled: true
detectors: harris+fit,fast+fit,susan+fit
frames: 0:10
points: true
