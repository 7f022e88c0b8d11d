# The calibration campaign of the detectors' error models (issue 20; vision/point_uncertainty.h,
# scripts/calibrate.py, docs/estimator.md "Uncertainty"). The shipped defaults (DefaultErrorModel)
# were fitted on exactly these conditions; the validation campaign (validation.yaml) uses none of
# them: other scenes, noise levels, seeds 11 and up, geometries, impairments and light profiles.
#
#   /usr/bin/python3 scripts/campaign.py run scenes/campaigns/calibration.yaml --dir results/cal
#   /usr/bin/python3 scripts/calibrate.py results/cal --out scenes/error_models/calibrated.yaml
name: calibration
conditions:
  - {name: paper, scene: ../paper.yaml}
  - {name: noisy_sensor, scene: ../noisy_sensor.yaml}
  - {name: textured_tanker, scene: ../textured_tanker.yaml}
  - {name: realistic_day, scene: ../realistic_day.yaml}
  - {name: maneuver, scene: ../maneuver.yaml}
  - {name: dim_beacons, scene: ../dim_beacons.yaml}
seeds: [1, 2, 3]
detectors: all
points: true
