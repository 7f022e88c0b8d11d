# Beyond the paper (issue 19): acquisition amid distractors. scenes/textured_tanker.yaml (the
# detailed PBR tanker, its ten director lights lit) with two white anti-collision strobes under the
# fuselage flashing at 1.2 and 1.0 Hz (FAR 25.1401), bright points in no truth that come and go,
# and no GPS/INS prior: every chain acquires from the detections alone at frame 0.
name: cold_start_textured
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

# No GPS/INS: acquisition from frame 0.
prior:
  source: none

# Gross-error thresholds of §4.2.
estimator:
  t1_px: 5
  t2_percent: 50

render:
  mesh: ../assets/tanker_detailed.glb
  shading: pbr
  sun_azimuth_deg: 45
  sun_elevation_deg: -2.5   # the horizon's dip at 8 km is 2.9 deg: the sun is still up
  # The director lights (assets/make_tanker.py prints them): distractors in no truth.
  lights:
    - {position: [-0.80, 12.00, -1.84], color: [1.0, 0.15, 0.1], intensity: 1.0, radius_m: 0.08}
    - {position: [-0.80, 11.25, -1.84], color: [1.0, 0.8, 0.1], intensity: 1.0, radius_m: 0.08}
    - {position: [-0.80, 10.50, -1.84], color: [0.2, 1.0, 0.3], intensity: 1.0, radius_m: 0.08}
    - {position: [-0.80, 9.75, -1.84], color: [1.0, 0.8, 0.1], intensity: 1.0, radius_m: 0.08}
    - {position: [-0.80, 9.00, -1.84], color: [1.0, 0.15, 0.1], intensity: 1.0, radius_m: 0.08}
    - {position: [0.80, 12.00, -1.84], color: [1.0, 0.15, 0.1], intensity: 1.0, radius_m: 0.08}
    - {position: [0.80, 11.25, -1.84], color: [1.0, 0.8, 0.1], intensity: 1.0, radius_m: 0.08}
    - {position: [0.80, 10.50, -1.84], color: [0.2, 1.0, 0.3], intensity: 1.0, radius_m: 0.08}
    - {position: [0.80, 9.75, -1.84], color: [1.0, 0.8, 0.1], intensity: 1.0, radius_m: 0.08}
    - {position: [0.80, 9.00, -1.84], color: [1.0, 0.15, 0.1], intensity: 1.0, radius_m: 0.08}
    # Anti-collision strobes (distractors): white, bright, flashing.
    - {position: [0, 2.0, -2.6], color: [1, 1, 1], intensity: 6, radius_m: 0.12, flash_hz: 1.2,
       flash_s: 0.2}
    - {position: [0, -14.0, -2.3], color: [1, 1, 1], intensity: 6, radius_m: 0.12, flash_hz: 1.0,
       flash_s: 0.2, phase_s: 0.1}
