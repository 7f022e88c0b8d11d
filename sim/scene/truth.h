// Ground truth per frame: each beacon's projection with the true pose (§4.1 model), and whether the
// camera sees it: "in view" = in front and inside the image; "visible" = in view and not hidden by
// the tanker's own mesh, as the renderer's depth test decides (render/renderer.h).
#pragma once

#include <string>
#include <vector>

#include "estimator/imaging_model.h"

namespace mvrp {

struct Scene;

struct BeaconTruth {
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();
  double depth = 0;
  bool in_view = false;  // in front of the camera and inside the image
  bool visible = false;  // in view and not occluded (== in_view when nothing was rendered)
};

// Truth for one frame; `rendered_visible` (one flag per beacon, from the renderer) may be null.
std::vector<BeaconTruth> FrameTruth(const Scene& scene, const Pose& truth,
                                    const std::vector<bool>* rendered_visible = nullptr);

// CSV header and rows, `visible_column` names the last column ("in_view" or "visible").
std::string TruthCsvHeader(const std::string& visible_column);
std::string TruthCsvRows(int frame, const std::vector<BeaconTruth>& truth, bool use_visible);

}  // namespace mvrp
