# Beyond the paper (issue 19): the rendezvous, from 342 m (300 m astern, 170 m below) to the paper's
# pre-contact point (0, 80, 60), along the paper's line of sight (the tanker stays in the same
# camera's view: its elevation goes from 29.5 to 36.9 deg). At the far end the layout spans 46 px
# and beacons 2 and 3 are 8 px apart: the lights are a few pixels and merge. No GPS/INS prior:
# acquisition from the detections alone until the first ok fix (the paper's §6: "would not work
# well ... more than 200 m"). README "Acquisition" lists the range of each detector's first fix.
name: rendezvous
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

# (0, 300, 170) to pre-contact (0, 80, 60): one image per -4 m in y and -2 m in z, 56 frames.
trajectory:
  segments:
    - from: [0, 300, 170, 0, 0, 0]
      to: [0, 80, 60, 0, 0, 0]
      step: [0, -4, -2, 0, 0, 0]

# No GPS/INS: acquisition from frame 0, and on every frame until a fix.
prior:
  source: none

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
