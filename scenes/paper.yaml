# The paper's simulation set-up (Li, Mu, Wang, Peng, §5.1).
#
# Field of view: §5.1 derives fx, fy from Vega Prime's projection matrix but gives no number. We use
# a 55° horizontal field of view (fx = fy = 491.8 px at 512 px width). At the contact end
# (0, 45, 25) the nose beacon 1 lies 0.31 fy below the principal point (v = 343 of 384) and the wing
# beacons 4 and 7 lie 0.36 fx either side of it (u = 79 and 433 of 512): every beacon stays more
# than 40 px inside the image along the whole trajectory, outside the border any detector skips,
# while the beacons are still as large as that margin allows (a wider view makes them smaller).
name: paper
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
