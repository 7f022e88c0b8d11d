// Ground truth per frame: each beacon's projection with the true pose (§4.1 model), and whether the
// camera sees it. Without a rendered depth image "in view" means in front and inside the image;
// with one, also not hidden by the tanker's own mesh.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "estimator/imaging_model.h"

namespace mvrp {

struct Scene;

struct BeaconTruth {
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();
  double depth = 0;
  bool in_view = false;   // in front of the camera and inside the image
  bool visible = false;   // in view and not occluded (== in_view when no depth image was given)
};

// Distance (metres) by which the mesh may lie in front of a beacon before it counts as hidden:
// beacons sit a few centimetres proud of the hull, so grazing views must not hide them.
constexpr double kOcclusionToleranceM = 0.25;

// Truth for one frame. `depth` (CV_32F, metres, 0 = background) may be empty.
std::vector<BeaconTruth> FrameTruth(const Scene& scene, const Pose& truth, const cv::Mat& depth = cv::Mat());

// CSV header and rows, `visible_column` names the last column ("in_view" or "visible").
std::string TruthCsvHeader(const std::string& visible_column);
std::string TruthCsvRows(int frame, const std::vector<BeaconTruth>& truth, bool use_visible);

}  // namespace mvrp
