# The validation campaign of the per-point uncertainty (issue 20; docs/results.md "Uncertainty").
# None of its conditions is one the error models were fitted on (calibration.yaml: paper,
# noisy_sensor, textured_tanker, realistic_day, maneuver, dim_beacons at seeds 1-3): other scenes,
# 2x and 3x the noisy_sensor noise, other beacon intensities, camera pitch and field of view, a
# lens, other suns on the textured tanker, turbulence, the boom, long range, and seeds 11-40.
# Every condition has sensor noise, so that every seed is its own trial (campaigns.md). The
# mismatched light profile goes through recorded frames (scripts/psf_frames.py, results.md).
#
#   /usr/bin/python3 scripts/campaign.py run scenes/campaigns/validation.yaml --dir results/val
name: validation
conditions:
  - {name: noise12, scene: ../noisy_sensor.yaml, set: {render.sensor.noise_sigma: 12}}
  - {name: noise8, scene: ../noisy_sensor.yaml, set: {render.sensor.noise_sigma: 8}}
  - {name: night, scene: ../night.yaml}
  - {name: sun_glare, scene: ../sun_glare.yaml}
  - {name: paper_like, scene: ../paper_like.yaml}
  - {name: bright_beacons, scene: ../noisy_sensor.yaml, set: {render.beacon.intensity: 3}}
  - {name: pitch34_fov50, scene: ../noisy_sensor.yaml,
     set: {camera.pitch_deg: 34, camera.hfov_deg: 50}}
  - {name: wide_angle_lens, scene: ../wide_angle_lens.yaml, set: {render.sensor.noise_sigma: 3}}
  - {name: textured_low_sun, scene: ../textured_tanker.yaml,
     set: {render.sun_elevation_deg: 10, render.sun_azimuth_deg: 120, render.sensor.noise_sigma: 3}}
  - {name: turbulent, scene: ../turbulent_flight.yaml, set: {render.sensor.noise_sigma: 3}}
  - {name: contact_boom, scene: ../contact_boom.yaml, set: {render.sensor.noise_sigma: 3}}
  - {name: rendezvous, scene: ../rendezvous.yaml, set: {render.sensor.noise_sigma: 3}}
seeds: {from: 11, count: 30}
detectors: harris,harris+fit,fast+fit,susan+fit
