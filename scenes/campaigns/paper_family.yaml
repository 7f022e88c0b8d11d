# A 200-sweep campaign over the paper scene family (scripts/campaign.py; README "Campaigns"):
# 5 scenes x 20 seeds x 2 values of T1, the paper's three detectors. The seed drives the sensor
# noise of every frame and the GPS/INS prior of the first.
#
#   /usr/bin/python3 scripts/campaign.py run scenes/campaigns/paper_family.yaml --dir results/family
name: paper_family
scenes: [../paper.yaml, ../noisy_sensor.yaml, ../maneuver.yaml, ../turbulent_flight.yaml,
         ../dim_beacons.yaml]
seeds: {from: 1, count: 20}
grid:
  estimator.t1_px: [5, 8]
detectors: harris,susan,fast
