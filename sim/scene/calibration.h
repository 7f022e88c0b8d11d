// Camera calibration files: what `camera: {calibration: FILE}` in a scene and `mvrp run
// --calibration` read, told apart by content:
//   OpenCV FileStorage YAML (first line "%YAML:1.0", read with cv::FileStorage): image_width,
//     image_height, camera_matrix (3x3), distortion_coefficients (4, 5, 8, 12 or 14 values;
//     optional);
//   ROS camera_info YAML (read with yaml-cpp): image_width, image_height, camera_matrix {rows: 3,
//     cols: 3, data: [9]}, distortion_model (plumb_bob or rational_polynomial),
//     distortion_coefficients {data: [...]}; the other keys of camera_info are ignored.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "estimator/imaging_model.h"

namespace mvrp {

struct Calibration {
  Intrinsics intrinsics;
  std::vector<double> distortion;  // OpenCV's order (k1, k2, p1, p2[, k3[, k4, k5, k6 ...]])
  std::string format;              // "opencv" or "ros"
  bool HasDistortion() const;
};
// "" or "FILE:LINE:COL: KEY: expected ..., got ..." (LINE:COL where the key is, or 1:1). The file
// must be a regular file of at most kMaxCalibrationBytes (read once, bounded: a FIFO, a device or
// a directory is refused before it is read), and what it holds must pass CheckCalibration: the
// one check of a camera for `camera.calibration` in a scene and `mvrp run --calibration` alike.
constexpr std::uintmax_t kMaxCalibrationBytes = 1u << 20;  // 1 MiB
constexpr double kMaxDistortionCoefficient = 1e4;
std::string ReadCalibration(const std::string& path, Calibration* out);

// "" or "KEY: expected ..., got ...": the image within 1..16384 pixels a side, fx and fy within
// [1, 1e6] px, cx within [-width, 2 width] and cy within [-height, 2 height] (the ranges a scene's
// camera has), every distortion coefficient finite and within ±kMaxDistortionCoefficient, and a
// lens that does not fold over (CheckLensDoesNotFold).
std::string CheckCalibration(const Calibration& c);

// "" when, along 32 rays from the principal point, OpenCV's distortion model (cv::projectPoints,
// every coefficient it takes) moves a point steadily outward until it is 20 % beyond the image's
// farthest corner; else where it turns back (a lens that folds over maps two directions to one
// pixel, so no undistortion can be right) or never gets that far.
std::string CheckLensDoesNotFold(const Calibration& c);

// Undistorts pixel points of the calibrated camera to the pinhole K (in place); no-op without
// distortion.
void UndistortToPinhole(const Calibration& c, std::vector<Eigen::Vector2d>* points);

// The camera of the imaging model (size, K and the lens: k1, k2, p1, p2, k3, which is what
// estimator/imaging_model.h models; a file with other non-zero coefficients is refused). "" or the
// located error.
std::string LoadCameraCalibration(const std::string& path, Intrinsics* K);

}  // namespace mvrp
