# Beyond the paper: the approach with relative attitude. From pre-contact the tanker drifts 1.5 m
# right and turns to psi = 3, theta = -1.5, phi = 3 degrees at (1.5, 60, 40), then returns to the
# level contact position (0, 45, 25): 41 + 30 = 71 frames, 0.5 m per frame in y and z.
name: maneuver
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

trajectory:
  segments:
    - from: [0, 80, 60, 0, 0, 0]
      to: [1.5, 60, 40, 3, -1.5, 3]
      step: [0.0375, -0.5, -0.5, 0.075, -0.0375, 0.075]
    - from: [1.5, 60, 40, 3, -1.5, 3]
      to: [0, 45, 25, 0, 0, 0]
      step: [-0.05, -0.5, -0.5, -0.1, 0.05, -0.1]

# GPS/INS prior for the first frame (§4.3): truth plus Gaussian noise (m, m, m, deg, deg, deg).
prior:
  sigma: [0.5, 0.5, 0.5, 1.0, 1.0, 1.0]
  seed: 7

# Gross-error thresholds of §4.2.
estimator:
  t1_px: 5
  t2_percent: 50
