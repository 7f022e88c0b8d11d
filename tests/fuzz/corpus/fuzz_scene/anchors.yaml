camera: {width: 32, height: 32, hfov_deg: 40}
beacons: [&b [0, 1, 0], [1, 0, 0], [0, 0, 1], *b]
trajectory:
  segments:
    - {from: [0, 80, 60, 0, 0, 0], to: &p [0, 79, 59, 0, 0, 0], step: [0, -0.5, -0.5, 0, 0, 0]}
    - {from: *p, to: [0, 79, 59, 0, 0, 2], step: [0, 0, 0, 0, 0, 1]}
