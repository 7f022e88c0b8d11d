#include "estimator/pnp.h"

#include <gtest/gtest.h>

#include "estimator/mvrp.h"
#include "tests/estimator/paper_scene.h"

namespace mvrp {
namespace {

using testing::kPaperPitchDeg;
using testing::MaxError;
using testing::Offset;
using testing::PaperBeacons;
using testing::PaperCamera;

TEST(SolvePnpEstimate, AgreesWithCeresOnExactPoints) {
  const auto beacons = PaperBeacons();
  MvrpOptions o;
  o.sigma_px = 0.05;  // exact points: ok under the integrity rule too
  const MvrpEstimator est(PaperCamera(), kPaperPitchDeg, beacons, o);
  for (const Pose& truth : {testing::PreContact(), testing::Contact(), Pose{1, 60, 40, 3, -2, 4}}) {
    const auto uv = testing::ProjectBeacons(truth, beacons);
    const Pose start = Offset(truth, 1, -1, 1, 1, -1, 1);
    const FrameEstimate ceres = est.Estimate(uv, start);
    ASSERT_EQ(ceres.status, FrameStatus::kOk);
    const FrameEstimate cv =
        SolvePnpEstimate(PaperCamera(), kPaperPitchDeg, beacons, uv, ceres.pairs, start, o);
    ASSERT_EQ(cv.status, FrameStatus::kOk);
    EXPECT_EQ(cv.pairs.size(), ceres.pairs.size());
    EXPECT_LT(MaxError(cv.pose, ceres.pose), 1e-6);
    EXPECT_LT(MaxError(cv.pose, truth), 1e-6);
    EXPECT_LT(cv.reproj_rms_px, 1e-6);
    EXPECT_GE(cv.t_lm_ms, 0.0);
  }
}

TEST(SolvePnpEstimate, TooFewPairsIsLost) {
  const auto beacons = PaperBeacons();
  const Pose truth = testing::Contact();
  const auto uv = testing::ProjectBeacons(truth, beacons);
  const Pose start = Offset(truth, 1, 0, 0, 0, 0, 0);
  const FrameEstimate f = SolvePnpEstimate(PaperCamera(), kPaperPitchDeg, beacons, uv,
                                           {{0, 0, 0}, {1, 1, 0}}, start, MvrpOptions{});
  EXPECT_EQ(f.status, FrameStatus::kLost);
  EXPECT_EQ(f.pose.Vector(), start.Vector());
}

}  // namespace
}  // namespace mvrp
