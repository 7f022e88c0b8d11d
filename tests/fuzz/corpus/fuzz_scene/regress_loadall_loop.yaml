# The paper's simulation set-up (Li, Mu, Wang, Peng, §5.1).
#
# Field of view: §5.1 derives fx, fy from Vega Prime's projection matrix but 0.5, -0.5, 0, 0, 0]

# GPS/INS prior for the first framegives no number. We use
# a 55° horizontal field of view (fx = fy = 491.8 px at 512 px width). At the contact end
# (0, 45, 25) the nose beacon 1 lies 0.31 fy below the principal point (v = 343 of 384) and the win0, -4.33, -2.48]
  - [-16.12, -6.98, -0.94]

# Pre-contact (0, 80, 60) to (0, 45, 25): one image per -0.5 m in y and z, 71 frames.
, -0.5, 0, 0, 0]

# GPS/INS prior for the first frame (§4.3): truth plus Gaussian noise (m
      step: [0, -0.5, -0.5, 0, 0, 0]

# GPS/INS prior for the first frame (§4.3): truth plus Gaussian noise (m, m, m, deg, deg, deg).
prior:
  sigma: [0.5, 0.5, 0.5, 1.0, 1.0, 1.0]
  seed: 7

# Gross-error thresholds of §4.2.
estimator:
  t1_px: 5
  t2_percent: 50
