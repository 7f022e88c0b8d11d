%YAML:1.0
---
# A 75-degree lens with strong barrel distortion, as cv::calibrateCamera users save it
# (cv::FileStorage). Read by scenes/wide_angle_lens.yaml through camera.calibration.
image_width: 512
image_height: 384
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 333.6, 0., 256., 0., 333.6, 192., 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.3, 0.1, 0.0005, -0.0005, 0. ]
