# Acquisition over 200 seeds (issue 19; scripts/campaign.py, README "Acquisition"): the paper and
# textured-tanker scenes, the GPS/INS prior 10 m and 10 deg per axis (truth_noise, acquisition on)
# or none at all, the three +fit detectors; the first 11 frames (the first fix is what is
# measured). The seed drives the prior's noise (and the sensor noise, which these scenes do not
# have: under `none` every seed renders and estimates the same frames).
#
#   /usr/bin/python3 scripts/campaign.py run scenes/campaigns/acquisition.yaml --dir results/acq
name: acquisition
scenes: [../paper.yaml, ../textured_tanker.yaml]
seeds: {from: 1, count: 200}
grid:
  prior.source: [truth_noise, none]
set:
  prior.sigma: [10, 10, 10, 10, 10, 10]
  acquisition.enabled: true
detectors: harris+fit,fast+fit,susan+fit
frames: "0:10"
