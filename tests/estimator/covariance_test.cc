#include "estimator/covariance.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <random>

#include "estimator/mvrp.h"
#include "tests/estimator/paper_scene.h"

namespace mvrp {
namespace {

using testing::kPaperPitchDeg;
using testing::PaperBeacons;
using testing::PaperCamera;

// Gaussian pixel noise sigma = 0.5 px, 200 seeds, full MVRP estimate: the errors (m, deg) agree
// with the covariance at the truth (the Cramér–Rao bound). Sampling bounds are ~4 sigma: for
// d^2 ~ chi2(6), mean over 200 has standard deviation sqrt(12 / 200) = 0.245; a sample variance
// over 200 has relative standard deviation sqrt(2 / 200) = 0.1. The seeds are fixed, so the test is
// deterministic; the bounds say how surprising a failure would be.
void CheckMonteCarlo(const Pose& truth) {
  const auto beacons = PaperBeacons();
  const double sigma = 0.5;
  const int kRuns = 200;
  Eigen::Matrix<double, 6, 6> crb;
  ASSERT_TRUE(PoseCovariance(PaperCamera(), kPaperPitchDeg, beacons, truth, sigma, &crb));
  const Eigen::LLT<Eigen::Matrix<double, 6, 6>> llt(crb);
  ASSERT_EQ(llt.info(), Eigen::Success);

  MvrpOptions paper_rule;  // the statuses of the paper: this checks the covariance, not them
  paper_rule.integrity = false;
  const MvrpEstimator est(PaperCamera(), kPaperPitchDeg, beacons, paper_rule);
  const auto exact = testing::ProjectBeacons(truth, beacons);
  double sum_d2 = 0;
  Eigen::Matrix<double, 6, 1> sum_sq = Eigen::Matrix<double, 6, 1>::Zero();
  for (int seed = 0; seed < kRuns; ++seed) {
    std::mt19937 rng(1000 + seed);
    const auto uv = testing::AddNoise(exact, sigma, &rng);
    const Pose start = testing::Offset(truth, 0.5, -0.5, 0.5, 0.5, -0.5, 0.5);
    const FrameEstimate f = est.Estimate(uv, start);
    ASSERT_EQ(f.status, FrameStatus::kOk) << "seed " << seed;
    ASSERT_EQ(f.pairs.size(), 7u);
    const Eigen::Matrix<double, 6, 1> e = f.pose.Vector() - truth.Vector();
    sum_d2 += e.dot(llt.solve(e));
    sum_sq += e.cwiseAbs2();
    if (seed == 0) {  // the covariance at the solution is close to the one at the truth
      Eigen::Matrix<double, 6, 6> at_solution;
      ASSERT_TRUE(
          PoseCovariance(PaperCamera(), kPaperPitchDeg, beacons, f.pose, sigma, &at_solution));
      for (int k = 0; k < 6; ++k) EXPECT_NEAR(at_solution(k, k) / crb(k, k), 1.0, 0.05);
    }
  }
  const double mean_d2 = sum_d2 / kRuns;
  EXPECT_GT(mean_d2, 6.0 - 4 * 0.245);
  EXPECT_LT(mean_d2, 6.0 + 4 * 0.245);
  for (int k = 0; k < 6; ++k) {
    const double ratio = sum_sq[k] / kRuns / crb(k, k);
    EXPECT_GT(ratio, 0.6) << "component " << k;
    EXPECT_LT(ratio, 1.45) << "component " << k;
  }
}

TEST(PoseCovariance, MonteCarloAgreesAtPreContact) { CheckMonteCarlo(testing::PreContact()); }
TEST(PoseCovariance, MonteCarloAgreesAtContact) { CheckMonteCarlo(testing::Contact()); }

TEST(PoseCovariance, ScalesWithSigmaSquaredAndShrinksCloser) {
  const auto beacons = PaperBeacons();
  Eigen::Matrix<double, 6, 6> a, b, c;
  ASSERT_TRUE(
      PoseCovariance(PaperCamera(), kPaperPitchDeg, beacons, testing::PreContact(), 1.0, &a));
  ASSERT_TRUE(
      PoseCovariance(PaperCamera(), kPaperPitchDeg, beacons, testing::PreContact(), 0.5, &b));
  ASSERT_TRUE(PoseCovariance(PaperCamera(), kPaperPitchDeg, beacons, testing::Contact(), 1.0, &c));
  EXPECT_LT((a - 4 * b).norm(), 1e-9 * a.norm());
  EXPECT_LT(c(1, 1), a(1, 1));  // range is better determined at contact than at pre-contact
  EXPECT_LT((a - a.transpose()).norm(), 1e-12 * a.norm());
}

TEST(PoseCovariance, SingularForCollinearBeaconsAndTooFew) {
  Eigen::Matrix<double, 6, 6> cov;
  const std::vector<Eigen::Vector3d> collinear = {{-5, 0, 0}, {0, 0, 0}, {5, 0, 0}, {10, 0, 0}};
  EXPECT_FALSE(
      PoseCovariance(PaperCamera(), kPaperPitchDeg, collinear, testing::PreContact(), 0.5, &cov));
  auto two = PaperBeacons();
  two.resize(2);
  EXPECT_FALSE(
      PoseCovariance(PaperCamera(), kPaperPitchDeg, two, testing::PreContact(), 0.5, &cov));
}

}  // namespace
}  // namespace mvrp
