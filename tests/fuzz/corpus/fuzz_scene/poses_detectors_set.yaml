name: seed_poses
seed: 3
camera: {width: 64, height: 48, fx: 50, fy: 50, cx: 31.5, cy: 23.5, pitch_deg: 10}
beacons: [[0, 1, 0], [1, 0, 0], [0, 0, 1], [-1, 0, 0]]
trajectory:
  poses:
    - [0, 30, 10, 0, 0, 0]
    - [0.5, 29, 9, 1, -1, 2]
prior: {sigma: [1, 1, 1, 1, 1, 1], seed: 9}
render:
  mesh: none.glb
  msaa_samples: 2
  sun_color: [1, 1, 0.9]
  draw_beacons: false
  beacon: {radius_m: 0.2, intensity: 3, psf_sigma_px: 1}
  sensor: {exposure: 1.5, gamma: 2.2, noise_sigma: 2, seed: 4}
estimator: {t1_px: 4, t2_percent: 40, min_pairs: 4}
detectors:
  harris: {k: 0.04}
  fast+subpix: {threshold: 30}
--set
estimator.t1_px=3
camera.hfov_deg=60
camera.fx=~
render.sensor.seed=5
trajectory={poses: [[0, 40, 20, 0, 0, 0]]}
