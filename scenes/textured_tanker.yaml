# Beyond the paper: the paper's set-up on a tanker as users have them. The detailed asset
# (assets/tanker_detailed.glb: panel lines, access panels, windows, markings and a serial number,
# aerials, control-surface gaps, a metallic-grey skin with roughness variation, in procedural
# textures) shaded with glTF's metallic-roughness BRDF (render.shading: pbr), so that the skin
# glints where the geometry sends the sun into the camera; a sun just below the UAV's horizontal
# plane, ahead and to the right (dawn or dusk at refuelling altitude, where the horizon dips about
# 3 deg), so that the lower flanks and nacelles the camera sees are sunlit and glint; and the two
# rows of director lights under the forward fuselage (red, yellow, green, yellow, red), lit as
# distractors. Same camera, beacons, 71 frames, prior and estimator as scenes/paper.yaml, so that
# the two tables compare.
name: textured_tanker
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
