// Scoring a chain's frame against the truth (sim/pipeline/scoring.h), on a hand-made estimate
// whose errors, NEES, HMI and misleading flags are worked out here by hand.
#include "sim/pipeline/scoring.h"

#include <gtest/gtest.h>

#include "sim/pipeline/detector_chain.h"
#include "sim/pipeline/frame_source.h"

namespace mvrp {
namespace {

constexpr const char* kPaper = MVRP_SOURCE_DIR "/scenes/paper.yaml";

TEST(Scoring, HandMadeEstimateGivesHandComputedErrorsNeesAndFlags) {
  Scene scene;
  ASSERT_EQ(LoadScene(kPaper, &scene), "");
  SourceFrame in;
  in.index = 7;
  in.truth_pose = Pose{1.0, 80.0, 60.0, -179.0, 0.0, 0.0};
  in.truth = FrameTruth(scene, in.truth_pose);
  auto chain = DetectorChain::CreateExternal(scene, "given", in.truth_pose);
  ChainFrame cf;
  // Off by 0.3 m in x and 0.4 m in z (0.5 m), and by 2 degrees of yaw across the +-180 wrap.
  cf.mvrp.pose = Pose{1.3, 80.0, 60.4, 179.0, 0.0, 0.0};
  cf.mvrp.status = FrameStatus::kOk;
  IntegrityResult& i = cf.mvrp.integrity;
  i.has_covariance = true;
  i.cov = Eigen::Matrix<double, 6, 6>::Identity();
  i.cov.topLeftCorner<3, 3>() *= 0.04;  // sigma 0.2 m; attitude sigma 1 degree
  i.pl_pos_m = 0.45;                    // below the 0.5 m error: HMI
  i.pl_att_deg = 5;
  i.excluded = {Match{3, 0, 0.0}, Match{5, 1, 0.0}};  // beacons 3 and 5
  cf.pnp = cf.mvrp;
  cf.pnp.pose = in.truth_pose;  // exact
  cf.pnp.integrity.pl_pos_m = 0.45;
  MvrpOptions options = EstimatorOptions(scene);
  options.monitor.alert_limit_m = 0.4;  // the mvrp error is beyond it too: misleading
  std::vector<FrameRow> rows;
  AppendFrameRows(in, *chain, cf, options, &rows);
  ASSERT_EQ(rows.size(), 2u);
  const FrameRow& m = rows[0];
  EXPECT_EQ(m.estimator, EstimatorKind::kMvrp);
  EXPECT_EQ(m.frame, 7);
  EXPECT_NEAR(m.pos_error_m, 0.5, 1e-9);
  EXPECT_NEAR(m.att_error_deg, 2.0, 1e-9) << "the yaw error wraps: 179 - (-179) = -2";
  // NEES = (0.3^2 + 0.4^2) / 0.04 + 2^2 / 1 = 6.25 + 4.
  EXPECT_NEAR(m.nees, 10.25, 1e-9);
  EXPECT_TRUE(m.hmi);
  EXPECT_TRUE(m.misleading);
  EXPECT_EQ(m.excluded, (std::vector<int>{3, 5}));
  EXPECT_EQ(m.sigma_px, chain->sigma_px());
  const FrameRow& p = rows[1];
  EXPECT_EQ(p.estimator, EstimatorKind::kSolvePnp);
  EXPECT_NEAR(p.pos_error_m, 0.0, 1e-12);
  EXPECT_NEAR(p.nees, 0.0, 1e-12);
  EXPECT_FALSE(p.hmi);
  EXPECT_FALSE(p.misleading);
  // Not `ok`: never HMI nor misleading, whatever the error.
  cf.mvrp.status = FrameStatus::kUnchecked;
  rows.clear();
  AppendFrameRows(in, *chain, cf, options, &rows);
  EXPECT_FALSE(rows[0].hmi);
  EXPECT_FALSE(rows[0].misleading);
}

}  // namespace
}  // namespace mvrp
