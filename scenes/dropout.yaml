# Beyond the paper (issue 19): the paper's approach with an outage. Every beacon is dark from frame
# 30 to frame 37 (a cloud, the boom, a turn: here beacon faults limited to a window of frames,
# render.beacon_faults[].frames), and lit again from frame 38. The chains start from the paper's
# GPS/INS prior and track; acquisition (on here) finds the tanker again from the detections alone
# once four beacons are back. Same camera, beacons, 71 frames and estimator as scenes/paper.yaml.
name: dropout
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

# The plain tanker with Lambert shading, named here so that the paper reproduction (and the
# regression tolerances) never move with the renderer's defaults (scenes/textured_tanker.yaml
# is the detailed, PBR-shaded one).
render:
  mesh: ../assets/tanker.glb
  shading: lambert
  beacon_faults:
    - {beacon: 0, mode: failed, frames: [30, 37]}
    - {beacon: 1, mode: failed, frames: [30, 37]}
    - {beacon: 2, mode: failed, frames: [30, 37]}
    - {beacon: 3, mode: failed, frames: [30, 37]}
    - {beacon: 4, mode: failed, frames: [30, 37]}
    - {beacon: 5, mode: failed, frames: [30, 37]}
    - {beacon: 6, mode: failed, frames: [30, 37]}

acquisition:
  enabled: true
