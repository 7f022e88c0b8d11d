# Beyond the paper: the paper's approach at night. Sky, ambient and hull dark (no sun), the
# beacons bright, the tanker's navigation and anti-collision lights on as distractors, a sensor
# with gamma 2.2, read noise and an auto-exposure loop that raises the gain in the dark, blooming
# of the saturated lights. Same 71 frames as scenes/paper.yaml.
name: night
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
  sun_color: [0, 0, 0]
  ambient_color: [0.015, 0.016, 0.02]
  sky_zenith: [0.002, 0.003, 0.008]
  sky_horizon: [0.010, 0.012, 0.020]
  beacon:
    intensity: 1.0
  sensor:
    gamma: 2.2
    noise_sigma: 2
  auto_exposure:
    target: 0.02            # a night scene stays dark: meter for a dim mean
    time_constant_s: 0.3
    max_gain: 8
  bloom:
    spill: 0.5

  # The tanker's own lights (distractors, in no truth): steady navigation lights at the wingtips
  # (red left, green right) and the tail, a red anti-collision beacon on the belly flashing at
  # 1 Hz, white wingtip strobes at 1.2 Hz (FAR 25.1401: 40-100 flashes a minute).
  lights:
    - {position: [-25.1, -12.3, 0.6], color: [1.0, 0.05, 0.02], intensity: 1.2}
    - {position: [25.1, -12.3, 0.6], color: [0.05, 1.0, 0.3], intensity: 1.2}
    - {position: [0, -27.6, 2.4], color: [1, 1, 1], intensity: 1.0}
    - {position: [0, 10.0, -1.86], color: [1.0, 0.05, 0.02], intensity: 3, radius_m: 0.2,
       flash_hz: 1.0, flash_s: 0.12}
    - {position: [-25.1, -12.0, 0.6], color: [1, 1, 1], intensity: 6, flash_hz: 1.2,
       flash_s: 0.08, phase_s: 0.3}
    - {position: [25.1, -12.0, 0.6], color: [1, 1, 1], intensity: 6, flash_hz: 1.2,
       flash_s: 0.08, phase_s: 0.3}
