// Issue 22 item 2: the single-fault protection levels by the linearised downdate (the default)
// against the re-solved ones (`fault_pl_resolve: 1`) on every shipped scene: its camera, beacons
// and trajectory (every 2nd frame), with each visible beacon's truth projection plus seeded
// Gaussian noise of 0.3 px as the points (so the frames pass the test and the levels run). The
// stated tolerance: 0.1 % of the re-solved level plus 0.1 mm / 0.0001 degree (measured: 2e-7).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "estimator/mvrp.h"
#include "sim/scene/scene.h"
#include "sim/scene/truth.h"

namespace mvrp {
namespace {

namespace fs = std::filesystem;

TEST(FaultProtectionLevels, LinearisedAgreesWithReSolvedOnEveryShippedScene) {
  int compared = 0;
  double worst_pos = 0, worst_att = 0;
  for (const auto& e : fs::directory_iterator(std::string(MVRP_SOURCE_DIR) + "/scenes")) {
    if (e.path().extension() != ".yaml") continue;
    Scene s;
    ASSERT_EQ(LoadScene(e.path().string(), &s), "") << e.path();
    MvrpOptions lin = EstimatorOptions(s), res = lin;
    lin.monitor.fault_pl_resolve = false;
    res.monitor.fault_pl_resolve = true;
    const MvrpEstimator a(s.intrinsics, s.pitch_deg, s.beacons, lin);
    const MvrpEstimator b(s.intrinsics, s.pitch_deg, s.beacons, res);
    std::mt19937_64 rng(7);
    std::normal_distribution<double> noise(0.0, 0.3);
    for (size_t f = 0; f < s.trajectory.size(); f += 2) {
      const Pose& truth = s.trajectory[f];
      std::vector<Eigen::Vector2d> points;
      for (const BeaconTruth& t : FrameTruth(s, truth, nullptr))
        if (t.in_view) points.push_back(t.uv + Eigen::Vector2d(noise(rng), noise(rng)));
      const FrameEstimate x = a.Estimate(points, truth), y = b.Estimate(points, truth);
      if (y.integrity.fault_subsets == 0 || y.integrity.excluded.size() ||
          !std::isfinite(y.integrity.pl_pos_m))
        continue;
      ASSERT_EQ(x.integrity.fault_subsets, y.integrity.fault_subsets) << e.path() << " " << f;
      const double dp = std::fabs(x.integrity.pl_pos_m - y.integrity.pl_pos_m);
      const double da = std::fabs(x.integrity.pl_att_deg - y.integrity.pl_att_deg);
      EXPECT_LE(dp, 1e-3 * y.integrity.pl_pos_m + 1e-4) << e.path() << " frame " << f;
      EXPECT_LE(da, 1e-3 * y.integrity.pl_att_deg + 1e-4) << e.path() << " frame " << f;
      worst_pos = std::max(worst_pos, dp / y.integrity.pl_pos_m);
      worst_att = std::max(worst_att, da / y.integrity.pl_att_deg);
      ++compared;
    }
  }
  EXPECT_GT(compared, 100);
  std::printf("compared %d frames; largest relative difference: position %.2e, attitude %.2e\n",
              compared, worst_pos, worst_att);
}

}  // namespace
}  // namespace mvrp
