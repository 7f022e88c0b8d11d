#include "estimator/imaging_model.h"

#include <sstream>

namespace mvrp {

Eigen::Matrix<double, 6, 1> Pose::Vector() const {
  Eigen::Matrix<double, 6, 1> v;
  v << x, y, z, psi, theta, phi;
  return v;
}

Pose Pose::FromVector(const Eigen::Matrix<double, 6, 1>& v) {
  return Pose{v[0], v[1], v[2], v[3], v[4], v[5]};
}

Eigen::Matrix<double, 6, 1> Pose::Params() const {
  Eigen::Matrix<double, 6, 1> p;
  p << x, y, z, DegToRad(psi), DegToRad(theta), DegToRad(phi);
  return p;
}

Pose Pose::FromParams(const Eigen::Matrix<double, 6, 1>& p) {
  return Pose{p[0], p[1], p[2], RadToDeg(p[3]), RadToDeg(p[4]), RadToDeg(p[5])};
}

Intrinsics Intrinsics::FromHorizontalFov(int width, int height, double hfov_deg) {
  Intrinsics k;
  k.width = width;
  k.height = height;
  k.fx = 0.5 * width / std::tan(0.5 * DegToRad(hfov_deg));
  k.fy = k.fx;
  k.cx = 0.5 * width;
  k.cy = 0.5 * height;
  return k;
}

std::string Intrinsics::Check() const {
  std::ostringstream e;
  if (width <= 0 || height <= 0)
    e << "image size must be positive, got " << width << "x" << height;
  else if (!(fx > 0) || !(fy > 0))
    e << "focal lengths must be positive, got fx=" << fx << " fy=" << fy;
  else if (!std::isfinite(cx) || !std::isfinite(cy))
    e << "principal point must be finite";
  return e.str();
}

Eigen::Matrix3d Intrinsics::K() const {
  Eigen::Matrix3d k;
  k << fx, 0, cx, 0, fy, cy, 0, 0, 1;
  return k;
}

Eigen::Matrix4d CameraFromUav(double pitch_deg) {
  const double a = DegToRad(pitch_deg), ca = std::cos(a), sa = std::sin(a);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  // M_e * Rx(alpha)^T
  m.block<3, 3>(0, 0) << 1, 0, 0, 0, sa, -ca, 0, ca, sa;
  return m;
}

Eigen::Matrix4d UavFromTanker(const Pose& X) {
  double R[9];
  TankerRotation(DegToRad(X.psi), DegToRad(X.theta), DegToRad(X.phi), R);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<3, 3>(0, 0) = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(R);
  m.block<3, 1>(0, 3) << X.x, X.y, X.z;
  return m;
}

Eigen::Matrix4d CameraFromTanker(const Pose& X, double pitch_deg) {
  return CameraFromUav(pitch_deg) * UavFromTanker(X);
}

Pose PoseFromUavFromTanker(const Eigen::Matrix4d& m) {
  const Eigen::Matrix3d R = m.block<3, 3>(0, 0);
  Pose X;
  X.x = m(0, 3);
  X.y = m(1, 3);
  X.z = m(2, 3);
  // R = Rz(psi) Rx(theta) Ry(phi): row 2 = (-cos(theta) sin(phi), sin(theta), cos(theta) cos(phi)),
  // column 1 = (-sin(psi) cos(theta), cos(psi) cos(theta), sin(theta)).
  X.theta = RadToDeg(std::atan2(R(2, 1), std::hypot(R(2, 0), R(2, 2))));
  X.phi = RadToDeg(std::atan2(-R(2, 0), R(2, 2)));
  X.psi = RadToDeg(std::atan2(-R(0, 1), R(1, 1)));
  return X;
}

Pose PoseFromCameraFromTanker(const Eigen::Matrix4d& camera_from_tanker, double pitch_deg) {
  // camera_from_uav is a rotation: its inverse is its transpose.
  Eigen::Matrix4d uav_from_camera = Eigen::Matrix4d::Identity();
  uav_from_camera.block<3, 3>(0, 0) = CameraFromUav(pitch_deg).block<3, 3>(0, 0).transpose();
  return PoseFromUavFromTanker(uav_from_camera * camera_from_tanker);
}

double WrapDegrees(double deg) {
  double w = std::fmod(deg, 360.0);
  if (w <= -180.0) w += 360.0;
  if (w > 180.0) w -= 360.0;
  return w;
}

Projection Project(const Intrinsics& K, const Eigen::Matrix4d& camera_from_tanker,
                   const Eigen::Vector3d& p_tanker) {
  const Eigen::Vector3d pc =
      camera_from_tanker.block<3, 3>(0, 0) * p_tanker + camera_from_tanker.block<3, 1>(0, 3);
  Projection p;
  p.depth = pc.z();
  p.in_front = pc.z() > 0;
  if (p.in_front) {
    p.uv << K.fx * pc.x() / pc.z() + K.cx, K.fy * pc.y() / pc.z() + K.cy;
    p.in_image = p.uv.x() >= -0.5 && p.uv.x() < K.width - 0.5 && p.uv.y() >= -0.5 &&
                 p.uv.y() < K.height - 0.5;
  }
  return p;
}
}  // namespace mvrp
