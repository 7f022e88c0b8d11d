// The same pose problem solved by OpenCV (a cross-check of the LM of §4.3, not part of the paper):
// cv::solvePnP with SOLVEPNP_ITERATIVE from an extrinsic guess, on given correspondences. OpenCV
// solves for camera_from_tanker (Rodrigues vector and translation); the result is converted back to
// the paper's (x, y, z, psi, theta, phi) through the fixed camera_from_uav of §4.1.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "estimator/imaging_model.h"
#include "estimator/matching.h"

namespace mvrp {

// Returns false (pose untouched) for fewer than 3 pairs or when OpenCV reports failure.
bool SolvePnpPose(const Intrinsics& K, double pitch_deg,
                  const std::vector<Eigen::Vector3d>& beacons_tanker,
                  const std::vector<Eigen::Vector2d>& extracted, const std::vector<Match>& pairs,
                  const Pose& initial, Pose* pose);

}  // namespace mvrp
