#include "estimator/lm_pose.h"

#include <gtest/gtest.h>

#include "tests/estimator/paper_scene.h"

namespace mvrp {
namespace {

using testing::Contact;
using testing::kPaperPitchDeg;
using testing::MaxError;
using testing::Offset;
using testing::PaperBeacons;
using testing::PaperCamera;
using testing::PreContact;

std::vector<Match> Identity(int n) {
  std::vector<Match> m;
  for (int i = 0; i < n; ++i) m.push_back(Match{i, i, 0});
  return m;
}

TEST(SolveLmPose, ExactPointsFromPerturbedStartReachTruth) {
  const auto beacons = PaperBeacons();
  for (const Pose& truth : {PreContact(), Contact(), Pose{1, 60, 40, 3, -2, 4}}) {
    const auto uv = testing::ProjectBeacons(truth, beacons);
    const Pose start = Offset(truth, 1, -1, 1, 1, -1, 1);
    Pose est;
    LmPoseSummary s;
    ASSERT_TRUE(SolveLmPose(PaperCamera(), kPaperPitchDeg, beacons, uv, Identity(7), start,
                            LmPoseOptions{}, &est, &s))
        << s.message;
    EXPECT_LT(MaxError(est, truth), 1e-6) << s.message;
    EXPECT_GT(s.initial_cost, 1.0);
    EXPECT_LT(s.final_cost, 1e-12);
  }
}

TEST(SolveLmPose, ThreePairsSufficeTwoDoNot) {
  const auto beacons = PaperBeacons();
  const Pose truth = Contact();
  const auto uv = testing::ProjectBeacons(truth, beacons);
  Pose est = truth;
  const Pose start = Offset(truth, 0.2, 0.2, -0.2, 0.2, 0.2, -0.2);
  // Beacons 0, 3, 6 (nose and wing tips): P3P has up to 4 exact solutions; from near the truth LM
  // finds the true one.
  const std::vector<Match> three = {{0, 0, 0}, {3, 3, 0}, {6, 6, 0}};
  ASSERT_TRUE(
      SolveLmPose(PaperCamera(), kPaperPitchDeg, beacons, uv, three, start, LmPoseOptions{}, &est));
  EXPECT_LT(MaxError(est, truth), 1e-6);
  const std::vector<Match> two = {{0, 0, 0}, {3, 3, 0}};
  Pose untouched = start;
  EXPECT_FALSE(SolveLmPose(PaperCamera(), kPaperPitchDeg, beacons, uv, two, start, LmPoseOptions{},
                           &untouched));
  EXPECT_EQ(untouched.Vector(), start.Vector());
}

TEST(ProjectionJacobian, MatchesCentralDifferences) {
  const auto beacons = PaperBeacons();
  const Pose X{0.5, 60, 40, 5, -3, 2};
  Eigen::Matrix<double, Eigen::Dynamic, 6> J;
  ASSERT_TRUE(ProjectionJacobian(PaperCamera(), kPaperPitchDeg, beacons, X, &J));
  ASSERT_EQ(J.rows(), 14);
  const double h = 1e-6;
  for (int k = 0; k < 6; ++k) {
    Eigen::Matrix<double, 6, 1> p = X.Params(), q = X.Params();
    p[k] += h;
    q[k] -= h;
    const auto up = testing::ProjectBeacons(Pose::FromParams(p), beacons);
    const auto uq = testing::ProjectBeacons(Pose::FromParams(q), beacons);
    for (int i = 0; i < 7; ++i) {
      const Eigen::Vector2d d = (up[i] - uq[i]) / (2 * h);
      EXPECT_NEAR(J(2 * i, k), d.x(), 1e-4 * (1 + std::abs(d.x())));
      EXPECT_NEAR(J(2 * i + 1, k), d.y(), 1e-4 * (1 + std::abs(d.y())));
    }
  }
}

TEST(ProjectionJacobian, FailsForABeaconBehindTheCamera) {
  const Pose behind{0, -50, 0, 0, 0, 0};  // tanker behind and below the camera's view
  Eigen::Matrix<double, Eigen::Dynamic, 6> J;
  EXPECT_FALSE(ProjectionJacobian(PaperCamera(), kPaperPitchDeg, PaperBeacons(), behind, &J));
}

TEST(ReprojectionRms, IsRootMeanSquareOfPairDistances) {
  const auto beacons = PaperBeacons();
  const Pose truth = PreContact();
  auto uv = testing::ProjectBeacons(truth, beacons);
  uv[0] += Eigen::Vector2d(3, 4);  // 5 px
  uv[1] += Eigen::Vector2d(0, 1);  // 1 px
  const std::vector<Match> pairs = {{0, 0, 0}, {1, 1, 0}};
  EXPECT_NEAR(ReprojectionRms(PaperCamera(), kPaperPitchDeg, beacons, uv, pairs, truth),
              std::sqrt((25.0 + 1.0) / 2), 1e-9);
  EXPECT_EQ(ReprojectionRms(PaperCamera(), kPaperPitchDeg, beacons, uv, {}, truth), 0.0);
}

}  // namespace
}  // namespace mvrp
