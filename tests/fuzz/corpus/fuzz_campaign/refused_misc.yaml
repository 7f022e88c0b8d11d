scenes: [../../../../scenes/paper.yaml, ../../../../scenes/paper.yaml]
seeds: [1, true, 2020-01-01]
grid: {estimator.t1_px: [5, 5], 1: [2]}
set: {k: !!binary aGk=, j: !!set {a: null}}
points: yes
