camera: {width: 32, height: 32, hfov_deg: 40}
beacons: [[0, 1, 0], [1, 0, 0], [0, 0, 1]]
trajectory: {csv: /dev/zero}
