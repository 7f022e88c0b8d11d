# The paper's set-up (scenes/paper.yaml) seen through a wide-angle lens with strong barrel
# distortion: 75 degrees horizontal, k1 = -0.3, k2 = 0.1 and a little decentring (Brown-Conrady,
# OpenCV's coefficients), read from an OpenCV calibration file. The renderer draws a pinhole image
# that covers the lens's field of view and resamples it; the truth, the matching, the LM residual
# and solvePnP all project through the same lens model (estimator/imaging_model.h).
name: wide_angle_lens
seed: 1

camera:
  calibration: cameras/wide_angle_opencv.yaml
  pitch_deg: 38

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
      to: [0, 45, 25, 0, 0, 0]
      step: [0, -0.5, -0.5, 0, 0, 0]

prior:
  sigma: [0.5, 0.5, 0.5, 1.0, 1.0, 1.0]
  seed: 7
