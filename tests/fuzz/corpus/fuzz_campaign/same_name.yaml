# Two scenes of one file name: two conditions, scenes/paper and fuzz_scene/paper.
scenes: [../../../../scenes/paper.yaml, ../fuzz_scene/paper.yaml, ../../../../scenes/night.yaml]
grid: {estimator.t1_px: [5, 8], estimator.t2_percent: [30, 50]}
seeds: [0, 999999999999999999]
detectors: harris
