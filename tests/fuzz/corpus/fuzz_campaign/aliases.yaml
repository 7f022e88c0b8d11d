# Anchors, aliases and merge keys, as a campaign may use them.
conditions:
  - {name: a, scene: ../../../../scenes/paper.yaml, set: &common {render.sensor.noise_sigma: 3}}
  - {name: b, scene: ../../../../scenes/noisy_sensor.yaml, set: {<<: *common, camera.hfov_deg: 50}}
  - {name: c, scene: ../../../../scenes/night.yaml, set: *common}
seeds: &seeds [1, 2, 3]
detectors: &d harris
frames: 7
