# Beyond the paper: the boom operator lowers the boom and swings it across the tanker's belly
# during the paper's approach (pitch 88 -> 80 deg, roll -20 -> +20 deg, fully extended), so that
# the boom passes in front of beacons: a beacon behind it is visible = 0 in truth.csv, its light is
# not drawn, and N_miss counts only the visible ones. (With `follow: true`, the default, the boom
# aims at the receiver's receptacle; from the paper's camera, 25 m below the tanker, it then stays
# by the tail and hides nothing.)
name: contact_boom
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

boom:
  follow: false
  max_pitch_deg: 90
  from: [88, -20, 6]     # pitch (deg below horizontal), roll (deg toward +X), extension (m)
  to: [80, 20, 6]
