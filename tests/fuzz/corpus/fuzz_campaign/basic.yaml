# A small campaign: 2 scenes x 2 values x 2 seeds.
scenes: [../../../../scenes/paper.yaml, ../../../../scenes/noisy_sensor.yaml]
seeds: [1, 2]
grid: {estimator.t1_px: [5, 8]}
detectors: fast,oracle
frames: "0:70:35"
