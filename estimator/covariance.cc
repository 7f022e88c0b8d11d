#include "estimator/covariance.h"

#include <Eigen/Eigenvalues>

#include "estimator/lm_pose.h"

namespace mvrp {

namespace {

bool Covariance(const Intrinsics& K, double pitch_deg, const std::vector<Eigen::Vector3d>& beacons,
                const Pose& pose, double sigma_px, const PointWhitenings* whitenings,
                Eigen::Matrix<double, 6, 6>* cov) {
  if (beacons.size() < 3) return false;
  Eigen::Matrix<double, Eigen::Dynamic, 6> J;
  if (!ProjectionJacobian(K, pitch_deg, beacons, pose, &J)) return false;
  // Columns to (m, deg): dX_rad = dX_deg * pi/180, so J_deg = J_rad * pi/180 on the angle columns.
  Eigen::Matrix<double, 6, 1> scale;
  scale << 1, 1, 1, DegToRad(1), DegToRad(1), DegToRad(1);
  J = J * scale.asDiagonal();
  if (whitenings) {
    for (size_t i = 0; i < beacons.size(); ++i) {
      const Eigen::Matrix<double, 2, 6> rows = (*whitenings)[i] * J.block<2, 6>(2 * i, 0);
      J.block<2, 6>(2 * i, 0) = rows;
    }
    sigma_px = 1.0;  // the whitened residuals are unit
  }
  const Eigen::Matrix<double, 6, 6> JtJ = J.transpose() * J;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(JtJ);
  if (eig.info() != Eigen::Success) return false;
  const Eigen::Matrix<double, 6, 1> lambda = eig.eigenvalues();  // ascending
  if (!(lambda[5] > 0) || !(lambda[0] > 1e-12 * lambda[5])) return false;
  const Eigen::Matrix<double, 6, 6> V = eig.eigenvectors();
  *cov = sigma_px * sigma_px * V * lambda.cwiseInverse().asDiagonal() * V.transpose();
  return true;
}

}  // namespace

bool PoseCovariance(const Intrinsics& K, double pitch_deg,
                    const std::vector<Eigen::Vector3d>& beacons, const Pose& pose, double sigma_px,
                    Eigen::Matrix<double, 6, 6>* cov) {
  return Covariance(K, pitch_deg, beacons, pose, sigma_px, nullptr, cov);
}

bool PoseCovariance(const Intrinsics& K, double pitch_deg,
                    const std::vector<Eigen::Vector3d>& beacons, const Pose& pose,
                    const PointWhitenings& whitenings, Eigen::Matrix<double, 6, 6>* cov) {
  if (whitenings.size() != beacons.size()) return false;
  return Covariance(K, pitch_deg, beacons, pose, 1.0, &whitenings, cov);
}

}  // namespace mvrp
