camera: {width: 32, height: 32, hfov_deg: 40}
beacons: [[0, 1, 0], [1, 0, 0], [0, 0, 1]]
trajectory:
  segments: [&s {from: [0, 0, 0, 0, 0, 0], to: [0, 1000000, 0, 0, 0, 0], step: [0, 1, 0, 0, 0, 0]}, *s, *s, *s, *s, *s, *s, *s, *s, *s, *s, *s, *s, *s, *s, *s, *s, *s, *s, *s, *s, *s, *s, *s, *s, *s, *s, *s, *s, *s, *s, *s, *s, *s, *s, *s, *s, *s, *s, *s, *s]
