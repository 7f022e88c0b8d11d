// Lens distortion in the imaging model (issue 12): the projection and its inverse round-trip to
// 1e-6 px, agree with OpenCV's model, the LM fit with the distorting projection equals the pinhole
// fit on undistorted points, and a lens that folds over inside the image is refused.
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <random>

#include "estimator/lm_pose.h"
#include "estimator/pnp.h"
#include "tests/estimator/paper_scene.h"

namespace mvrp {
namespace {

using testing::kPaperPitchDeg;
using testing::PaperBeacons;

Intrinsics Lens(Distortion d) {
  Intrinsics K = testing::PaperCamera();
  K.distortion = d;
  return K;
}
const Distortion kBarrel{-0.3, 0.1, 0.001, -0.0015, 0.01};
const Distortion kPincushion{0.2, 0.05, -0.002, 0.001, 0};

TEST(Distortion, RoundTripWithinOneMicroPixelEverywhere) {
  for (const Distortion& d : {kBarrel, kPincushion}) {
    const Intrinsics K = Lens(d);
    ASSERT_EQ(K.Check(), "");
    double worst = 0;
    for (double v = -0.5; v <= K.height - 0.5; v += 7.25)
      for (double u = -0.5; u <= K.width - 0.5; u += 7.25) {
        Eigen::Vector2d xy;
        ASSERT_TRUE(NormalizedFromPixel(K, {u, v}, &xy)) << u << " " << v;
        const double p_c[3] = {xy.x() * 50, xy.y() * 50, 50};
        double uv[2];
        PixelFromCamera(K, p_c, uv);
        worst = std::max(worst, std::hypot(uv[0] - u, uv[1] - v));
      }
    EXPECT_LT(worst, 1e-6);
  }
}

TEST(Distortion, SameModelAsOpenCv) {
  const Intrinsics K = Lens(kBarrel);
  const cv::Mat km = (cv::Mat_<double>(3, 3) << K.fx, 0, K.cx, 0, K.fy, K.cy, 0, 0, 1);
  const cv::Mat dist =
      (cv::Mat_<double>(1, 5) << kBarrel.k1, kBarrel.k2, kBarrel.p1, kBarrel.p2, kBarrel.k3);
  std::vector<cv::Point3d> pts = {{0, 0, 10}, {3, -2, 10}, {-4, 2.5, 12}, {2.2, 1.7, 9}};
  std::vector<cv::Point2d> cv_uv;
  cv::projectPoints(pts, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), km, dist, cv_uv);
  for (size_t i = 0; i < pts.size(); ++i) {
    const double p[3] = {pts[i].x, pts[i].y, pts[i].z};
    double uv[2];
    PixelFromCamera(K, p, uv);
    EXPECT_NEAR(uv[0], cv_uv[i].x, 1e-9);
    EXPECT_NEAR(uv[1], cv_uv[i].y, 1e-9);
  }
}

// "It projects with distortion or undistorts the points: test both against each other."
TEST(Distortion, DistortingFitEqualsPinholeFitOnUndistortedPoints) {
  const auto beacons = PaperBeacons();
  const Intrinsics K = Lens(kBarrel), pinhole = testing::PaperCamera();
  std::mt19937 rng(7);
  std::vector<Match> all;
  for (int i = 0; i < 7; ++i) all.push_back(Match{i, i, 0});
  for (const Pose& truth :
       {testing::PreContact(), testing::Contact(), Pose{2, 55, 36, -5, 3, -6}}) {
    const Eigen::Matrix4d m = CameraFromTanker(truth, kPaperPitchDeg);
    std::vector<Eigen::Vector2d> distorted, undistorted;
    std::normal_distribution<double> n(0, 0.3);
    for (const auto& b : beacons) {
      const Projection p = Project(K, m, b);
      ASSERT_TRUE(p.in_image);
      distorted.push_back(p.uv + Eigen::Vector2d(n(rng), n(rng)));
      Eigen::Vector2d xy;
      ASSERT_TRUE(NormalizedFromPixel(K, distorted.back(), &xy));
      undistorted.emplace_back(pinhole.fx * xy.x() + pinhole.cx, pinhole.fy * xy.y() + pinhole.cy);
    }
    const Pose start = testing::Offset(truth, 0.5, -0.5, 0.5, 0.5, -0.5, 0.5);
    Pose a, b, c;
    ASSERT_TRUE(SolveLmPose(K, kPaperPitchDeg, beacons, distorted, all, start, {}, &a));
    ASSERT_TRUE(SolveLmPose(pinhole, kPaperPitchDeg, beacons, undistorted, all, start, {}, &b));
    ASSERT_TRUE(SolvePnpPose(K, kPaperPitchDeg, beacons, distorted, all, start, &c));
    // Not the same least-squares problem (the residuals live in different pixels), but the same
    // pose to well within its noise; without noise they are identical (below).
    EXPECT_LT((a.Vector() - b.Vector()).cwiseAbs().maxCoeff(), 0.05);
    EXPECT_LT((a.Vector() - c.Vector()).cwiseAbs().maxCoeff(), 0.05);
    // Ignoring the lens costs far more than that.
    Pose wrong;
    ASSERT_TRUE(SolveLmPose(pinhole, kPaperPitchDeg, beacons, distorted, all, start, {}, &wrong));
    EXPECT_GT((wrong.Vector() - truth.Vector()).head<3>().norm(),
              3 * (a.Vector() - truth.Vector()).head<3>().norm());
    // Exact points: both ways give the truth.
    std::vector<Eigen::Vector2d> exact, exact_u;
    for (const auto& bc : beacons) {
      exact.push_back(Project(K, m, bc).uv);
      exact_u.push_back(Project(pinhole, m, bc).uv);
    }
    ASSERT_TRUE(SolveLmPose(K, kPaperPitchDeg, beacons, exact, all, start, {}, &a));
    ASSERT_TRUE(SolveLmPose(pinhole, kPaperPitchDeg, beacons, exact_u, all, start, {}, &b));
    EXPECT_LT((a.Vector() - truth.Vector()).cwiseAbs().maxCoeff(), 1e-6);
    EXPECT_LT((b.Vector() - truth.Vector()).cwiseAbs().maxCoeff(), 1e-6);
  }
}

TEST(Distortion, ALensThatFoldsOverInsideTheImageIsRefused) {
  EXPECT_NE(Lens({-0.9, 0, 0, 0, 0}).Check().find("folds over"), std::string::npos);
  EXPECT_EQ(Lens({-0.3, 0.1, 0, 0, 0}).Check(), "");
  EXPECT_EQ(Lens({}).Check(), "");
}

}  // namespace
}  // namespace mvrp
