// The paper's §5.1 setup for estimator tests: beacons (Table 1), camera, poses; synthetic points.
#pragma once

#include <Eigen/Core>
#include <random>
#include <vector>

#include "estimator/imaging_model.h"

namespace mvrp::testing {

inline std::vector<Eigen::Vector3d> PaperBeacons() {
  return {{0, 15.79, -1.83},   {2.69, 6.75, 0.11},   {-2.69, 6.75, 0.11},   {16.12, -6.98, -0.94},
          {6.2, -4.33, -2.48}, {-6.2, -4.33, -2.48}, {-16.12, -6.98, -0.94}};
}
inline Intrinsics PaperCamera() { return Intrinsics::FromHorizontalFov(512, 384, 55); }
constexpr double kPaperPitchDeg = 38.0;
inline Pose PreContact() { return Pose{0, 80, 60, 0, 0, 0}; }
inline Pose Contact() { return Pose{0, 45, 25, 0, 0, 0}; }

// Exact images of the beacons at `truth` (all must be in front).
inline std::vector<Eigen::Vector2d> ProjectBeacons(const Pose& truth,
                                                   const std::vector<Eigen::Vector3d>& beacons) {
  const Eigen::Matrix4d m = CameraFromTanker(truth, kPaperPitchDeg);
  std::vector<Eigen::Vector2d> uv;
  for (const auto& b : beacons) uv.push_back(Project(PaperCamera(), m, b).uv);
  return uv;
}

inline std::vector<Eigen::Vector2d> AddNoise(std::vector<Eigen::Vector2d> uv, double sigma,
                                             std::mt19937* rng) {
  std::normal_distribution<double> n(0.0, sigma);
  for (auto& p : uv) p += Eigen::Vector2d(n(*rng), n(*rng));
  return uv;
}

inline Pose Offset(const Pose& p, double dx, double dy, double dz, double dpsi, double dtheta,
                   double dphi) {
  return Pose{p.x + dx, p.y + dy, p.z + dz, p.psi + dpsi, p.theta + dtheta, p.phi + dphi};
}

// Largest component error, metres and degrees.
inline double MaxError(const Pose& a, const Pose& b) {
  return (a.Vector() - b.Vector()).cwiseAbs().maxCoeff();
}

}  // namespace mvrp::testing
