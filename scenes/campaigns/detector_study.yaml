# The detector study of issue 22: six shipped scenes x 100 seeds, every detector, all frames (600
# sweeps). Each seed changes the sensor's read noise on the scenes that have it and the GPS/INS
# prior everywhere; the merge counts identical sweeps once (docs/campaigns.md).
#
#   /usr/bin/python3 scripts/campaign.py run scenes/campaigns/detector_study.yaml --dir results/study --jobs 2
#
# On 2 cores it takes about an hour (issue 22's measurement: a --detectors all sweep is about 4 s on
# one core). docs/results.md gives the scaling measured on a 24-sweep slice of it (seeds 1-4).
name: detector_study
scenes: [../paper.yaml, ../noisy_sensor.yaml, ../maneuver.yaml, ../dim_beacons.yaml,
         ../textured_tanker.yaml, ../realistic_day.yaml]
seeds: {from: 1, count: 100}
detectors: all
