# Beyond the paper: a recorded-flight replay. scenes/turbulent_flight.csv holds 141 poses at 20 Hz
# (0.25 m per frame in y and z) with light-turbulence perturbations of the relative pose
# (sums of sinusoids, up to ~0.6 m and ~1.2 degrees), written by scenes/make_turbulent_flight.py.
name: turbulent_flight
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
  csv: turbulent_flight.csv

# GPS/INS prior for the first frame (§4.3): truth plus Gaussian noise (m, m, m, deg, deg, deg).
prior:
  sigma: [0.5, 0.5, 0.5, 1.0, 1.0, 1.0]
  seed: 7

# Gross-error thresholds of §4.2.
estimator:
  t1_px: 5
  t2_percent: 50
