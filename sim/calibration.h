// Camera calibration files: what `camera: {calibration: FILE}` in a scene (and `mvrp run`) reads.
//
// Two formats, told apart by their content:
//  - OpenCV FileStorage YAML (what cv::calibrateCamera users save): image_width, image_height,
//    camera_matrix (3x3 !!opencv-matrix), distortion_coefficients (k1, k2, p1, p2[, k3], 1x4, 1x5
//    or 5x1; a longer vector only with zeros beyond k3);
//  - ROS camera_info YAML (camera_calibration_parsers): image_width, image_height,
//    camera_matrix: {rows: 3, cols: 3, data: [...]}, distortion_model: plumb_bob (or
//    rational_polynomial with zeros beyond k3), distortion_coefficients: {data: [k1, k2, p1, p2,
//    k3]}.
// Only square-to-the-axes cameras: the matrix's skew (row 0, column 1) must be 0.
#pragma once

#include <string>

#include "estimator/imaging_model.h"

namespace mvrp {

constexpr unsigned long long kMaxCalibrationFileBytes = 1u << 20;  // 1 MiB

// Fills *K (size, focal lengths, principal point, distortion) from the file. "" on success, else
// a one-line error naming the file and the key ("FILE: camera_matrix: expected ...").
std::string LoadCameraCalibration(const std::string& path, Intrinsics* K);

}  // namespace mvrp
