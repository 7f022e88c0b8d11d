// Pose covariance of the least-squares estimate of §4.3 (first order).
//
// With J = d(u, v)/dX stacked over the used beacons at pose X and i.i.d. Gaussian pixel noise of
// standard deviation sigma on every coordinate,
//     Cov(X) = sigma^2 (J^T J)^-1.
// At the solution this is the estimate's (linearised) covariance; evaluated at the truth it is the
// Cramér–Rao bound for Gaussian pixel noise. J is taken in metres and radians, and the result is
// converted to the units of Pose: metres and DEGREES (rows/columns 3..5 scaled by 180/pi).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "estimator/imaging_model.h"

namespace mvrp {

// beacons: only those used (matched). Returns false when a beacon is behind the camera, when
// there are fewer than 3, or when J^T J is singular (smallest eigenvalue <= 1e-12 x largest).
bool PoseCovariance(const Intrinsics& K, double pitch_deg,
                    const std::vector<Eigen::Vector3d>& beacons, const Pose& pose, double sigma_px,
                    Eigen::Matrix<double, 6, 6>* cov);
// The same with a covariance per used beacon's point, given as whitenings W_i (imaging_model.h):
// Cov(X) = (sum_i J_i^T W_i^T W_i J_i)^-1 (the weighted least-squares estimate's).
bool PoseCovariance(const Intrinsics& K, double pitch_deg,
                    const std::vector<Eigen::Vector3d>& beacons, const Pose& pose,
                    const PointWhitenings& whitenings, Eigen::Matrix<double, 6, 6>* cov);

}  // namespace mvrp
