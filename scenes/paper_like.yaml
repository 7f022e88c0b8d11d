# The paper's set-up (scenes/paper.yaml) seen through a plausible real camera, so that the paper's
# three detectors miss beacons at the paper's rate (its Table 3: N_miss 0.90 Harris, 0.03 SUSAN,
# 1.72 FAST), reached through the image alone: the beacon lights are 8 times the sensor's full
# well at the day exposure (a strobe-class light in a camera exposed for the hull) and bloom
# (80 % of the excess charge spills, mostly along the columns), with read noise of 2 DN, a 4 ms
# exposure's motion blur, 8 km haze and JPEG at quality 90. The saturated, bloomed discs are
# flat-topped and elongated: FAST's ring lies inside the flat top and Harris' window sees a bar
# more than a blob, while SUSAN's USAN still finds the blob. Measured with
#   mvrp sweep scenes/paper_like.yaml --detectors harris,susan,fast --no-plots --out DIR
# (README "Scenes of the renderer's impairments").
name: paper_like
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
  beacon:
    intensity: 8
  bloom:
    spill: 0.8
    streak_px: 6
  motion_blur:
    exposure_s: 0.004
    samples: 3
  haze:
    visibility_m: 8000
  jpeg_quality: 90
  sensor:
    noise_sigma: 2

# Nominal pixel noise for the integrity check (README, "Integrity"), measured here as the README
# says (the smallest multiple of the default without an HMI frame in a --detectors all sweep, then
# x 1.25): the bloomed, streaked discs bias these detectors along the columns far beyond what the
# clean scenes show. The others keep their defaults (no HMI frame with them).
detectors:
  harris+subpix: {sigma_px: 0.95}
  shi-tomasi-cv: {sigma_px: 1.15}
  shi-tomasi-cv+subpix: {sigma_px: 1.15}
  shi-tomasi-cv+fit: {sigma_px: 1.5}
  harris-cv+fit: {sigma_px: 1.0}
