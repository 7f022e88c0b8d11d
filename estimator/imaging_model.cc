#include "estimator/imaging_model.h"

#include <sstream>

#include <Eigen/Cholesky>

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
  else
    return CheckDistortion(*this);
  return e.str();
}

Eigen::Matrix3d Intrinsics::K() const {
  Eigen::Matrix3d k;
  k << fx, 0, cx, 0, fy, cy, 0, 0, 1;
  return k;
}

bool NormalizedFromPixel(const Intrinsics& K, const Eigen::Vector2d& uv, Eigen::Vector2d* xy) {
  const Eigen::Vector2d target((uv.x() - K.cx) / K.fx, (uv.y() - K.cy) / K.fy);
  if (K.distortion.IsZero()) {
    *xy = target;
    return true;
  }
  const Distortion& d = K.distortion;
  Eigen::Vector2d x = target;
  for (int it = 0; it < 50; ++it) {
    double xd, yd;
    Distort(d, x.x(), x.y(), &xd, &yd);
    const Eigen::Vector2d f(xd - target.x(), yd - target.y());
    if (f.norm() < 1e-14) {
      *xy = x;
      return true;
    }
    // Jacobian of Distort.
    const double r2 = x.squaredNorm();
    const double s = 1 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
    const double ds = d.k1 + r2 * (2 * d.k2 + 3 * d.k3 * r2);  // d s / d r²
    Eigen::Matrix2d J;
    J(0, 0) = s + 2 * ds * x.x() * x.x() + 2 * d.p1 * x.y() + 6 * d.p2 * x.x();
    J(0, 1) = 2 * ds * x.x() * x.y() + 2 * d.p1 * x.x() + 2 * d.p2 * x.y();
    J(1, 0) = J(0, 1);
    J(1, 1) = s + 2 * ds * x.y() * x.y() + 6 * d.p1 * x.y() + 2 * d.p2 * x.x();
    const double det = J.determinant();
    if (!(std::abs(det) > 1e-12) || !x.allFinite()) return false;
    x -= J.inverse() * f;
  }
  return false;
}

std::string CheckDistortion(const Intrinsics& K) {
  if (K.distortion.IsZero()) return "";
  const Distortion& d = K.distortion;
  for (double c : {d.k1, d.k2, d.p1, d.p2, d.k3})
    if (!std::isfinite(c)) return "distortion coefficients must be finite";
  // The largest undistorted radius the image needs: its corners' distorted radius, undistorted
  // radially, plus 20 %. Along that range the radial map r -> r s(r²) must increase.
  double rd = 0;
  for (double u : {-0.5, K.width - 0.5})
    for (double v : {-0.5, K.height - 0.5})
      rd = std::max(rd, std::hypot((u - K.cx) / K.fx, (v - K.cy) / K.fy));
  const auto radial = [&](double r) {
    const double r2 = r * r;
    return r * (1 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3)));
  };
  double prev = 0;
  for (int i = 1; i <= 4000; ++i) {
    const double r = 3.0 * rd * i / 4000.0;
    const double f = radial(r);
    if (!(f > prev)) {
      std::ostringstream e;
      e << "the lens model (k1, k2, k3) folds over at normalised radius " << r
        << ", inside the image (it reaches " << rd << " at the corners): not a physical lens";
      return e.str();
    }
    if (f > 1.2 * rd) break;
    prev = f;
  }
  for (double u : {-0.5, 0.5 * K.width, K.width - 0.5})
    for (double v : {-0.5, 0.5 * K.height, K.height - 0.5}) {
      Eigen::Vector2d xy;
      if (!NormalizedFromPixel(K, Eigen::Vector2d(u, v), &xy))
        return "the lens model cannot be inverted at pixel (" + std::to_string(u) + ", " +
               std::to_string(v) + "): the tangential terms p1, p2 are too large";
    }
  return "";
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

Eigen::Matrix<double, 6, 1> PoseDifference(const Pose& a, const Pose& b) {
  Eigen::Matrix<double, 6, 1> d = a.Vector() - b.Vector();
  for (int i = 3; i < 6; ++i) d[i] = WrapDegrees(d[i]);
  return d;
}

Projection Project(const Intrinsics& K, const Eigen::Matrix4d& camera_from_tanker,
                   const Eigen::Vector3d& p_tanker) {
  const Eigen::Vector3d pc =
      camera_from_tanker.block<3, 3>(0, 0) * p_tanker + camera_from_tanker.block<3, 1>(0, 3);
  Projection p;
  p.depth = pc.z();
  p.in_front = pc.z() > 0;
  if (p.in_front) {
    PixelFromCamera(K, pc.data(), p.uv.data());
    p.in_image = p.uv.x() >= -0.5 && p.uv.x() < K.width - 0.5 && p.uv.y() >= -0.5 &&
                 p.uv.y() < K.height - 0.5;
  }
  return p;
}

PointWhitenings WhitenPoints(const PointCovariances& cov, double sigma_px) {
  PointWhitenings w;
  w.reserve(cov.size());
  for (const Eigen::Matrix2d& c : cov) {
    const Eigen::LLT<Eigen::Matrix2d> llt(c);
    if (c.allFinite() && llt.info() == Eigen::Success && c(0, 0) > 0 && c(1, 1) > 0 &&
        c.determinant() > 1e-24) {
      const Eigen::Matrix2d L = llt.matrixL();
      w.push_back(L.inverse());
    } else {
      w.push_back(Eigen::Matrix2d::Identity() / sigma_px);
    }
  }
  return w;
}

}  // namespace mvrp
