%YAML:1.0
---
image_width: 512
image_height: 384
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 491.8, 0., 256., 0., 491.8, 192., 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 8
   dt: d
   data: [ -0.8, 0., 0., 0., 0., 0.1, 0., 0. ]
