# Beyond the paper: the paper's geometry seen by a noisier sensor. Gaussian read noise of 4 DN,
# display gamma 2.2 with the exposure lowered so the sky stays below saturation, dimmer and
# smaller beacon lights, and a low sun. Same 71 frames as scenes/paper.yaml.
# Measured: every paper detector is MORE accurate here than on scenes/paper.yaml (e.g. SUSAN's
# mean |e_y| 0.12 m against 0.55 m): the paper scene's bright beacons saturate into flat discs
# whose rims the corner detectors fire on, and saturation costs more than 4 DN of noise.
name: noisy_sensor
seed: 1

camera:
  width: 512
  height: 384
  hfov_deg: 55
  pitch_deg: 38        # optical axis pitched up from Y_U toward Z_U

# Table 1: the 7 navigation beacons in the tanker frame (X right, Y forward, Z up), metres.
beacons:
  - [0.00, 15.79, -1.83]
  - [2.69, 6.75, 0.11]
  - [-2.69, 6.75, 0.11]
  - [16.12, -6.98, -0.94]
  - [6.20, -4.33, -2.48]
  - [-6.20, -4.33, -2.48]
  - [-16.12, -6.98, -0.94]

# Pre-contact (0, 80, 60) to (0, 45, 25): one image per -0.5 m in y and z, 71 frames.
trajectory:
  segments:
    - from: [0, 80, 60, 0, 0, 0]
      to: [0, 45, 25, 0, 0, 0]
      step: [0, -0.5, -0.5, 0, 0, 0]

# GPS/INS prior for the first frame (§4.3): truth plus Gaussian noise (m, m, m, deg, deg, deg).
prior:
  sigma: [0.5, 0.5, 0.5, 1.0, 1.0, 1.0]
  seed: 7

# Gross-error thresholds of §4.2.
estimator:
  t1_px: 5
  t2_percent: 50

render:
  sun_elevation_deg: 25
  sun_azimuth_deg: 120
  beacon:
    radius_m: 0.18
    intensity: 0.9
  sensor:
    exposure: 0.9
    gamma: 2.2
    noise_sigma: 4
