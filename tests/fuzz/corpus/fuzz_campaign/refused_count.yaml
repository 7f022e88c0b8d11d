# Refused: 10^6 tasks, and a float count.
scenes: [../../../../scenes/paper.yaml]
grid: {a: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9], b: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9], c: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]}
seeds: {from: 1, count: 1.0e+3}
