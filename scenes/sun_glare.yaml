# Beyond the paper: the sun in the upper left of the field of view during the whole approach.
# Veiling glare around the sun, its disc and lens-flare ghosts on the line through the principal
# point (the ghosts are bright discs that are not beacons), with a display gamma that keeps the
# sky below saturation. Same 71 frames as scenes/paper.yaml.
name: sun_glare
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
  sun_azimuth_deg: -25
  sun_elevation_deg: 55
  glare:
    veil: 0.5
    halo_deg: 4
    sun_radiance: 100
    flare: 0.35
  sensor:
    gamma: 2.2
    exposure: 0.8
    noise_sigma: 1
