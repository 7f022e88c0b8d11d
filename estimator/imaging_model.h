// The camera imaging model of the MVRP method (paper §2, §4.1): pose chain M and intrinsics K.
//
// Frames (§2.1): tanker (T) and UAV (U) frames have X right, Y forward, Z up. The camera frame (C)
// has x right, y down, z along the optical axis. The camera sits at the UAV origin with its optical
// axis pitched UP by alpha from Y_U toward Z_U (§5.1, 38°, "looking up at the tanker").
//
// Pose (§2.2): X = (x, y, z, psi, theta, phi) is the tanker in the UAV frame, metres and degrees at
// every interface; radians only inside functions. The chain of §4.1 is
//     M = M_e * M_r(alpha, X_U) * M_t * M_r(psi, Z_T) * M_r(theta, X_T) * M_r(phi, Y_T)
// where the tanker rotations are right-handed (counter-clockwise seen from the axis' positive end)
// rotations of the tanker body, so  p_U = t + Rz(psi) Rx(theta) Ry(phi) p_T.  The paper's sign of
// M_r(alpha, X_U) is ambiguous; the one that makes the camera look up is  Rx(alpha)^T  (a rotation
// of the frame, not of the point), and M_e maps pitched-frame (X, Y, Z) to camera (X, -Z, Y), so
// that
//     x_C = X_U,   y_C = sin(a) Y_U - cos(a) Z_U,   z_C = cos(a) Y_U + sin(a) Z_U.
// A point at elevation alpha straight ahead lands on the optical axis.
//
// Pixels: OpenCV's convention. Integer coordinates are pixel centres, origin top-left, v down:
//     u = fx x_C / z_C + cx,   v = fy y_C / z_C + cy
// for a pinhole; with lens distortion (Brown–Conrady, OpenCV's k1, k2, p1, p2, k3) the normalised
// point (x, y) = (x_C / z_C, y_C / z_C) is distorted first (Distort below) and then scaled by K.
// PixelFromCamera is the one projection every caller uses (truth, matching, the LM residual with
// Ceres Jets, the covariance); NormalizedFromPixel inverts it.
// A pixel (i, j) covers [i - 0.5, i + 0.5) x [j - 0.5, j + 0.5); "in the image" means inside that
// area of some pixel. The renderer's GL projection (render/) is built from these K so that it draws
// a point exactly where this model projects it.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <string>
#include <vector>

namespace mvrp {

constexpr double kPi = 3.14159265358979323846;
inline double DegToRad(double deg) { return deg * kPi / 180.0; }
inline double RadToDeg(double rad) { return rad * 180.0 / kPi; }

// X = (x, y, z, psi, theta, phi): the tanker in the UAV frame; metres and degrees.
struct Pose {
  double x = 0, y = 0, z = 0;          // metres
  double psi = 0, theta = 0, phi = 0;  // degrees: yaw about Z_T, pitch about X_T, roll about Y_T

  // (x, y, z, psi, theta, phi) in metres and degrees.
  Eigen::Matrix<double, 6, 1> Vector() const;
  static Pose FromVector(const Eigen::Matrix<double, 6, 1>& v);
  // The same, angles in radians: the parameter block the estimator optimises.
  Eigen::Matrix<double, 6, 1> Params() const;
  static Pose FromParams(const Eigen::Matrix<double, 6, 1>& p);
};

// Brown–Conrady lens distortion of a normalised image point (x, y), OpenCV's model:
//     r² = x² + y²,  s = 1 + k1 r² + k2 r⁴ + k3 r⁶,
//     x_d = x s + 2 p1 x y + p2 (r² + 2 x²),   y_d = y s + p1 (r² + 2 y²) + 2 p2 x y.
struct Distortion {
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;
  bool IsZero() const { return k1 == 0 && k2 == 0 && p1 == 0 && p2 == 0 && k3 == 0; }
};

template <typename T>
void Distort(const Distortion& d, const T& x, const T& y, T* xd, T* yd) {
  const T r2 = x * x + y * y;
  const T s = T(1) + r2 * (T(d.k1) + r2 * (T(d.k2) + r2 * T(d.k3)));
  const T xo = x * s + T(2 * d.p1) * x * y + T(d.p2) * (r2 + T(2) * x * x);
  const T yo = y * s + T(d.p1) * (r2 + T(2) * y * y) + T(2 * d.p2) * x * y;
  *xd = xo;
  *yd = yo;
}

// Pinhole intrinsics K of §4.1 with the image size, and the lens distortion.
struct Intrinsics {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  Distortion distortion;

  // Square pixels from a horizontal field of view; principal point (W/2, H/2) as in §5.1.
  static Intrinsics FromHorizontalFov(int width, int height, double hfov_deg);
  // Empty when valid, else what is wrong.
  std::string Check() const;
  Eigen::Matrix3d K() const;
};

// Rotation of the tanker body in the UAV frame, R = Rz(psi) Rx(theta) Ry(phi), angles in radians.
template <typename T>
void TankerRotation(const T psi, const T theta, const T phi, T R[9]) {
  using std::cos;
  using std::sin;
  const T cp = cos(psi), sp = sin(psi), ct = cos(theta), st = sin(theta), cf = cos(phi),
          sf = sin(phi);
  // Rz(psi) * Rx(theta)
  const T a00 = cp, a01 = -sp * ct, a02 = sp * st;
  const T a10 = sp, a11 = cp * ct, a12 = -cp * st;
  const T a20 = T(0), a21 = st, a22 = ct;
  // ... * Ry(phi), Ry = [[cf, 0, sf], [0, 1, 0], [-sf, 0, cf]]
  R[0] = a00 * cf - a02 * sf;
  R[1] = a01;
  R[2] = a00 * sf + a02 * cf;
  R[3] = a10 * cf - a12 * sf;
  R[4] = a11;
  R[5] = a10 * sf + a12 * cf;
  R[6] = a20 * cf - a22 * sf;
  R[7] = a21;
  R[8] = a20 * sf + a22 * cf;
}

// p_C = M p_T for pose parameters params = (x, y, z, psi, theta, phi) in metres and radians and the
// camera pitch in radians. Templated so that Ceres can differentiate it.
template <typename T>
void CameraFromTankerPoint(const T* params, double pitch_rad, const T* p_t, T* p_c) {
  T R[9];
  TankerRotation(params[3], params[4], params[5], R);
  const T xu = R[0] * p_t[0] + R[1] * p_t[1] + R[2] * p_t[2] + params[0];
  const T yu = R[3] * p_t[0] + R[4] * p_t[1] + R[5] * p_t[2] + params[1];
  const T zu = R[6] * p_t[0] + R[7] * p_t[1] + R[8] * p_t[2] + params[2];
  const double ca = std::cos(pitch_rad), sa = std::sin(pitch_rad);
  p_c[0] = xu;
  p_c[1] = sa * yu - ca * zu;
  p_c[2] = ca * yu + sa * zu;
}

// The one projection: a camera-frame point with z_C > 0 to pixels (pinhole, then the lens).
template <typename T>
void PixelFromCamera(const Intrinsics& K, const T* p_c, T* uv) {
  if (K.distortion.IsZero()) {
    uv[0] = T(K.fx) * p_c[0] / p_c[2] + T(K.cx);
    uv[1] = T(K.fy) * p_c[1] / p_c[2] + T(K.cy);
    return;
  }
  T xd, yd;
  Distort(K.distortion, T(p_c[0] / p_c[2]), T(p_c[1] / p_c[2]), &xd, &yd);
  uv[0] = T(K.fx) * xd + T(K.cx);
  uv[1] = T(K.fy) * yd + T(K.cy);
}

// The inverse: the undistorted normalised point (x_C / z_C, y_C / z_C) whose image is the pixel
// uv (Newton's method on Distort, to 1e-14). False when it does not converge (a pixel outside the
// region where the lens model is one-to-one).
bool NormalizedFromPixel(const Intrinsics& K, const Eigen::Vector2d& uv, Eigen::Vector2d* xy);

// Empty when the distortion is one-to-one over the image (the radial factor's derivative stays
// positive out to the image corners' radius, with a margin), else what is wrong.
std::string CheckDistortion(const Intrinsics& K);

// The rigid transforms of the chain, as 4x4 matrices.
Eigen::Matrix4d CameraFromUav(double pitch_deg);
Eigen::Matrix4d UavFromTanker(const Pose& tanker_in_uav);
Eigen::Matrix4d CameraFromTanker(const Pose& tanker_in_uav, double pitch_deg);

// The inverse of UavFromTanker / CameraFromTanker: the pose (m, deg) of a rigid transform whose
// rotation is R = Rz(psi) Rx(theta) Ry(phi). From R: sin(theta) = R21, tan(phi) = -R20 / R22,
// tan(psi) = -R01 / R11; theta in [-90, 90], psi and phi in (-180, 180]. Degenerate at theta = ±90.
Pose PoseFromUavFromTanker(const Eigen::Matrix4d& uav_from_tanker);
Pose PoseFromCameraFromTanker(const Eigen::Matrix4d& camera_from_tanker, double pitch_deg);

// An angle in degrees wrapped to (-180, 180].
double WrapDegrees(double deg);
// a - b as (x, y, z, psi, theta, phi) in metres and degrees, the angles wrapped: the error of an
// estimate against its truth, or the step between two solutions.
Eigen::Matrix<double, 6, 1> PoseDifference(const Pose& a, const Pose& b);

// A tanker-frame point's image.
struct Projection {
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();  // pixels, valid only when in_front
  double depth = 0;                              // z_C, metres
  bool in_front = false;                         // z_C > 0
  bool in_image = false;                         // in front and inside the image area
};

Projection Project(const Intrinsics& K, const Eigen::Matrix4d& camera_from_tanker,
                   const Eigen::Vector3d& p_tanker);

// Per extracted point, the covariance C_i of its pixel position (px², u then v; vision/
// point_uncertainty.h). The estimator works with whitenings: W_i with W_i^T W_i = C_i^-1 (W_i =
// L_i^-1 for the Cholesky factor C_i = L_i L_i^T), so that W_i r_i of a residual r_i is unit
// Gaussian. A list of whitenings is indexed by point like the points; a null list means every
// point has sigma_px² I.
using PointCovariances = std::vector<Eigen::Matrix2d>;
using PointWhitenings = std::vector<Eigen::Matrix2d>;
// The whitenings of `cov` (empty: an empty list); a covariance that is not finite and positive
// definite gets sigma_px² I.
PointWhitenings WhitenPoints(const PointCovariances& cov, double sigma_px);

}  // namespace mvrp
