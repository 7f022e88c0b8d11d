# Integrity on every shipped scene of docs/results.md "Beyond the paper" (issue 23): one seed each,
# every detector, all frames; the merge gives, per scene, detector and estimator, the HMI and
# misleading bounds per `ok` frame and per independent trial (the frames' effective sample size).
#
#   /usr/bin/python3 scripts/campaign.py run scenes/campaigns/integrity.yaml --dir results/integrity
name: integrity
scenes: [../paper.yaml, ../noisy_sensor.yaml, ../maneuver.yaml, ../turbulent_flight.yaml,
         ../dim_beacons.yaml, ../textured_tanker.yaml, ../night.yaml, ../sun_glare.yaml,
         ../realistic_day.yaml, ../paper_like.yaml, ../contact_boom.yaml, ../wide_angle_lens.yaml]
seeds: [1]
detectors: all
