// The imaging model against an independent derivation (camera axes as vectors, Eigen AngleAxis
// rotations) and the sign conventions of design.md.
#include "estimator/imaging_model.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "tests/estimator/paper_scene.h"

namespace mvrp {
namespace {

const std::vector<Eigen::Vector3d> kTable1 = testing::PaperBeacons();

Intrinsics PaperK() { return testing::PaperCamera(); }

// Independent: camera axes expressed in the UAV frame, rotations from Eigen's AngleAxis.
Eigen::Vector2d ReferenceProjection(const Intrinsics& K, const Pose& X, double pitch_deg,
                                    const Eigen::Vector3d& p_t) {
  const double a = pitch_deg * M_PI / 180.0;
  const Eigen::Vector3d z_axis(0, std::cos(a), std::sin(a));  // optical axis, pitched up
  const Eigen::Vector3d x_axis(1, 0, 0);                      // image right = UAV right
  const Eigen::Vector3d y_axis = z_axis.cross(x_axis);        // image down
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(X.psi * M_PI / 180, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(X.theta * M_PI / 180, Eigen::Vector3d::UnitX()) *
                             Eigen::AngleAxisd(X.phi * M_PI / 180, Eigen::Vector3d::UnitY()))
                                .toRotationMatrix();
  const Eigen::Vector3d p_u = R * p_t + Eigen::Vector3d(X.x, X.y, X.z);
  const double depth = p_u.dot(z_axis);
  return {K.fx * p_u.dot(x_axis) / depth + K.cx, K.fy * p_u.dot(y_axis) / depth + K.cy};
}

Eigen::Vector2d Uv(const Pose& X, int beacon) {
  return Project(PaperK(), CameraFromTanker(X, 38.0), kTable1[beacon]).uv;
}

TEST(ImagingModel, IntrinsicsFromFov) {
  const Intrinsics K = PaperK();
  EXPECT_NEAR(K.fx, 256.0 / std::tan(27.5 * M_PI / 180), 1e-9);
  EXPECT_EQ(K.fx, K.fy);
  EXPECT_EQ(K.cx, 256.0);
  EXPECT_EQ(K.cy, 192.0);
  EXPECT_EQ(K.Check(), "");
  Intrinsics bad = K;
  bad.fx = -1;
  EXPECT_NE(bad.Check(), "");
}

TEST(ImagingModel, MatchesIndependentDerivation) {
  const std::vector<Pose> poses = {{0, 80, 60, 0, 0, 0},
                                   {0, 45, 25, 0, 0, 0},
                                   {1.5, 60, 40, 7, -4, 11},
                                   {-3, 55, 30, -12, 6, -9},
                                   {0.3, 70, 52, 2.5, 1.5, -3}};
  for (const Pose& X : poses) {
    const Eigen::Matrix4d M = CameraFromTanker(X, 38.0);
    for (const auto& b : kTable1) {
      const Projection p = Project(PaperK(), M, b);
      ASSERT_TRUE(p.in_front);
      const Eigen::Vector2d ref = ReferenceProjection(PaperK(), X, 38.0, b);
      EXPECT_NEAR(p.uv.x(), ref.x(), 1e-9);
      EXPECT_NEAR(p.uv.y(), ref.y(), 1e-9);
    }
  }
}

TEST(ImagingModel, TemplatedChainEqualsMatrixChain) {
  const Pose X{1, 50, 30, 10, -5, 20};
  const Eigen::Matrix4d M = CameraFromTanker(X, 38.0);
  const auto params = X.Params();
  for (const auto& b : kTable1) {
    double pc[3];
    CameraFromTankerPoint(params.data(), DegToRad(38.0), b.data(), pc);
    const Eigen::Vector3d ref = M.block<3, 3>(0, 0) * b + M.block<3, 1>(0, 3);
    EXPECT_NEAR((Eigen::Vector3d(pc[0], pc[1], pc[2]) - ref).norm(), 0.0, 1e-12);
  }
}

TEST(ImagingModel, PointAtPitchElevationIsOnOpticalAxis) {
  const double a = DegToRad(38.0);
  const Pose X{0, 100 * std::cos(a), 100 * std::sin(a), 0, 0, 0};
  const Projection p = Project(PaperK(), CameraFromTanker(X, 38.0), Eigen::Vector3d::Zero());
  EXPECT_NEAR(p.uv.x(), 256.0, 1e-9);
  EXPECT_NEAR(p.uv.y(), 192.0, 1e-9);
  EXPECT_NEAR(p.depth, 100.0, 1e-9);
}

TEST(ImagingModel, PaperPosesOrientation) {
  for (const Pose& X : {Pose{0, 80, 60, 0, 0, 0}, Pose{0, 45, 25, 0, 0, 0}}) {
    EXPECT_GT(Uv(X, 3).x(), 256.0) << "beacon 4 (x = +16.12) lands right of centre";
    EXPECT_LT(Uv(X, 6).x(), 256.0);
    EXPECT_GT(Uv(X, 0).y(), Uv(X, 3).y()) << "nose beacon 1 below wing beacon 4";
    EXPECT_GT(Uv(X, 0).y(), Uv(X, 6).y());
    EXPECT_NEAR(Uv(X, 1).x() - 256.0, 256.0 - Uv(X, 2).x(), 1e-9) << "symmetric pair";
  }
}

TEST(ImagingModel, SignsOfYawPitchRoll) {
  const Pose X0{0, 60, 40, 0, 0, 0};
  Pose yaw = X0, pitch = X0, roll = X0, right = X0, up = X0;
  yaw.psi = 5;      // counter-clockwise seen from above: the nose swings left
  pitch.theta = 5;  // about X_T: the nose rises
  roll.phi = 5;     // about Y_T (forward): the right wing goes down
  right.x = 2;      // the tanker moves right
  up.z = 42;        // the tanker moves up
  EXPECT_LT(Uv(yaw, 0).x(), Uv(X0, 0).x());
  EXPECT_LT(Uv(pitch, 0).y(), Uv(X0, 0).y());
  EXPECT_GT(Uv(roll, 3).y(), Uv(X0, 3).y());
  EXPECT_LT(Uv(roll, 6).y(), Uv(X0, 6).y());
  EXPECT_GT(Uv(right, 0).x(), Uv(X0, 0).x());
  EXPECT_LT(Uv(up, 0).y(), Uv(X0, 0).y());
}

TEST(ImagingModel, BehindCameraIsNotInImage) {
  const Projection p = Project(PaperK(), CameraFromTanker(Pose{0, -50, -30, 0, 0, 0}, 38.0),
                               Eigen::Vector3d::Zero());
  EXPECT_FALSE(p.in_front);
  EXPECT_FALSE(p.in_image);
}

TEST(ImagingModel, PixelAreaConvention) {
  Intrinsics K;
  K.width = 10;
  K.height = 10;
  K.fx = K.fy = 10;
  K.cx = K.cy = 0;
  // Camera looking straight along +Y_U (pitch 0): u = 10 x / y.
  auto at = [&](double x) {
    return Project(K, CameraFromTanker(Pose{x, 10, 0, 0, 0, 0}, 0.0), {0, 0, 0});
  };
  EXPECT_TRUE(at(-0.5).in_image);  // left edge of pixel 0
  EXPECT_FALSE(at(-0.51).in_image);
  EXPECT_TRUE(at(9.49).in_image);
  EXPECT_FALSE(at(9.5).in_image);  // right edge of pixel 9 is outside
}

}  // namespace
}  // namespace mvrp
