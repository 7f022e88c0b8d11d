// Iterative pose estimation (paper §4.3, step 5): Levenberg–Marquardt on the reprojection error.
//
// With N_M matched pairs (beacon FP_T^i <-> extracted pixel e_i) the pose X = (x, y, z, psi, theta,
// phi) solves
//     argmin_X  sum_i || e_i - pi(K M(X) FP_T^i) ||^2
// (the paper divides by N_M before squaring; a constant scale does not move the minimiser). The
// parameters are the paper's own six, in metres and radians inside; M(X) is the chain of §4.1
// (CameraFromTankerPoint). Needs N_M >= 3 (6 unknowns, 2 residuals a pair). Solved with Ceres:
// LEVENBERG_MARQUARDT, DENSE_QR, one thread, silent. A step that would put a matched beacon behind
// the camera is rejected by the solver (the residual reports failure there).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "estimator/imaging_model.h"
#include "estimator/matching.h"

namespace mvrp {

struct LmPoseOptions {
  int max_iterations = 50;
  // Ceres' relative tolerances, tight enough that exact data converges to ~1e-9 in the pose.
  double function_tolerance = 1e-12;
  double gradient_tolerance = 1e-12;
  double parameter_tolerance = 1e-10;
};

struct LmPoseSummary {
  bool usable = false;      // the solver returned a pose (converged or hit the iteration cap)
  bool converged = false;   // Ceres reported CONVERGENCE
  int iterations = 0;       // LM iterations (successful and unsuccessful)
  double initial_cost = 0;  // 1/2 sum of squared residuals, px^2
  double final_cost = 0;
  std::string message;  // Ceres' termination message
};

// Solves for the pose from `initial` using the given pairs (beacon index into beacons_tanker, point
// index into extracted). Returns false (pose untouched) with fewer than 3 pairs or when the solver
// fails outright; otherwise writes *pose (m, deg).
bool SolveLmPose(const Intrinsics& K, double pitch_deg,
                 const std::vector<Eigen::Vector3d>& beacons_tanker,
                 const std::vector<Eigen::Vector2d>& extracted, const std::vector<Match>& pairs,
                 const Pose& initial, const LmPoseOptions& options, Pose* pose,
                 LmPoseSummary* summary = nullptr, const PointWhitenings* whitenings = nullptr);
// With whitenings (imaging_model.h, indexed by point), the residual of pair i is W_i r_i: the
// weighted least squares of per-point covariances; null: the plain sum of squares above.

// The Jacobian d(u, v)/d(x, y, z, psi, theta, phi) of every beacon's projection at `pose`, rows
// (2i, 2i+1) for beacon i, columns in metres and RADIANS; from the same auto-differentiated
// residual as SolveLmPose. Returns false if a beacon is not in front of the camera.
bool ProjectionJacobian(const Intrinsics& K, double pitch_deg,
                        const std::vector<Eigen::Vector3d>& beacons_tanker, const Pose& pose,
                        Eigen::Matrix<double, Eigen::Dynamic, 6>* jacobian);

// sqrt(mean_i ||e_i - pi(K M(X) FP_T^i)||^2) over the pairs, pixels: the RMS of the 2-D
// reprojection distances. Infinity if a paired beacon is behind the camera; 0 for no pairs.
double ReprojectionRms(const Intrinsics& K, double pitch_deg,
                       const std::vector<Eigen::Vector3d>& beacons_tanker,
                       const std::vector<Eigen::Vector2d>& extracted,
                       const std::vector<Match>& pairs, const Pose& pose);

}  // namespace mvrp
