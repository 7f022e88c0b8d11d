name: validation
conditions:
  - {name: noise12, scene: ../../../../scenes/noisy_sensor.yaml, set: {render.sensor.noise_sigma: 12}}
  - {name: night, scene: ../../../../scenes/night.yaml}
  - scene: ../../../../scenes/paper.yaml
    set:
      camera.pitch_deg: 34
      camera.hfov_deg: 50
seeds: {from: 1, count: 3}
detectors: all
