// Acquisition (estimator/acquisition.h): P3P against poses it did not compute, the search on the
// paper's layout with noise and distractors, the mirror and wrong-triple cases that must never be
// `ok`, and the options' ranges.
#include "estimator/acquisition.h"

#include <gtest/gtest.h>

#include <random>

#include "tests/estimator/paper_scene.h"

namespace mvrp {
namespace {

using testing::AddNoise;
using testing::Contact;
using testing::kPaperPitchDeg;
using testing::PaperBeacons;
using testing::PaperCamera;
using testing::PreContact;
using testing::ProjectBeacons;

double PosError(const Pose& a, const Pose& b) { return PoseDifference(a, b).head<3>().norm(); }
double AttError(const Pose& a, const Pose& b) {
  return PoseDifference(a, b).tail<3>().cwiseAbs().maxCoeff();
}

TEST(P3P, RecoversRandomPosesAmongItsSolutions) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  int found = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(3 * u(rng), Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized())
            .toRotationMatrix();
    const Eigen::Vector3d t(2 * u(rng), 2 * u(rng), 8 + 4 * u(rng));
    std::array<Eigen::Vector3d, 3> X, f;
    for (int k = 0; k < 3; ++k) {
      X[k] = Eigen::Vector3d(3 * u(rng), 3 * u(rng), 3 * u(rng));
      f[k] = (R * X[k] + t) * (0.5 + std::abs(u(rng)));  // any length along the ray
    }
    std::array<Eigen::Matrix3d, 4> Rs;
    std::array<Eigen::Vector3d, 4> ts;
    const int n = SolveP3P(f, X, &Rs, &ts);
    ASSERT_LE(n, 4);
    bool match = false;
    for (int s = 0; s < n; ++s) {
      // Every solution puts each point on its ray (an independent check of the solver) ...
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d p = Rs[s] * X[k] + ts[s];
        EXPECT_GT(p.normalized().dot(f[k].normalized()), 1 - 1e-8) << trial << " " << s;
      }
      EXPECT_NEAR(Rs[s].determinant(), 1.0, 1e-9);
      // ... and one of them is the pose the points came from.
      match |= (Rs[s] - R).cwiseAbs().maxCoeff() < 1e-6 && (ts[s] - t).norm() < 1e-6;
    }
    found += match;
  }
  EXPECT_GE(found, 199);  // a near-double root may be lost once in a while, not more
}

TEST(P3P, DegenerateInputGivesNothing) {
  std::array<Eigen::Vector3d, 3> X = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0),
                                      Eigen::Vector3d(2, 0, 0)};  // collinear
  std::array<Eigen::Vector3d, 3> f = {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0.1, 0, 1),
                                      Eigen::Vector3d(0.2, 0, 1)};
  std::array<Eigen::Matrix3d, 4> Rs;
  std::array<Eigen::Vector3d, 4> ts;
  EXPECT_EQ(SolveP3P(f, X, &Rs, &ts), 0);
}

MvrpOptions Options(double sigma_px) {
  MvrpOptions o;
  o.sigma_px = sigma_px;
  return o;
}

TEST(Acquisition, FindsThePoseFromExactPointsAlongTheApproach) {
  const MvrpEstimator est(PaperCamera(), kPaperPitchDeg, PaperBeacons(), Options(0.01));
  Acquirer acq(PaperCamera(), kPaperPitchDeg, PaperBeacons(), AcquisitionOptions());
  for (const Pose& truth : {PreContact(), Contact(), Pose{2, 60, 40, 3, -2, 4}}) {
    const auto pts = ProjectBeacons(truth, PaperBeacons());
    const AcquiredEstimate a = acq.Acquire(est, pts, {}, nullptr);
    ASSERT_TRUE(a.search.found);
    EXPECT_EQ(a.estimate.status, FrameStatus::kOk);
    EXPECT_LT(PosError(a.estimate.pose, truth), 1e-3);
    EXPECT_LT(AttError(a.estimate.pose, truth), 1e-3);
    EXPECT_TRUE(a.search.early_stop);
    EXPECT_FALSE(a.ambiguous);
  }
}

TEST(Acquisition, FindsThePoseAmidDistractorsWithNoise) {
  std::mt19937 rng(11);
  const MvrpEstimator est(PaperCamera(), kPaperPitchDeg, PaperBeacons(), Options(0.3));
  Acquirer acq(PaperCamera(), kPaperPitchDeg, PaperBeacons(), AcquisitionOptions());
  std::uniform_real_distribution<double> U(0, 1);
  int ok = 0, wrong_ok = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const Pose truth{8 * (U(rng) - 0.5),  45 + 35 * U(rng),    25 + 35 * U(rng),
                     10 * (U(rng) - 0.5), 10 * (U(rng) - 0.5), 10 * (U(rng) - 0.5)};
    auto pts = AddNoise(ProjectBeacons(truth, PaperBeacons()), 0.3, &rng);
    for (int d = 0; d < 30; ++d) pts.emplace_back(511 * U(rng), 383 * U(rng));
    std::shuffle(pts.begin(), pts.end(), rng);  // no ranking: the given order is arbitrary
    const AcquiredEstimate a = acq.Acquire(est, pts, {}, nullptr);
    ASSERT_TRUE(a.search.found) << trial;
    if (a.estimate.status != FrameStatus::kOk)
      ADD_FAILURE() << trial << " " << ToString(a.estimate.status) << " "
                    << PosError(a.estimate.pose, truth);
    if (a.estimate.status == FrameStatus::kOk) {
      ++ok;
      wrong_ok += PosError(a.estimate.pose, truth) > 1.0 || AttError(a.estimate.pose, truth) > 2;
    }
    EXPECT_LT(a.search.hypotheses, AcquisitionOptions().max_hypotheses) << trial;
  }
  EXPECT_GE(ok, 18);
  EXPECT_EQ(wrong_ok, 0);
}

TEST(Acquisition, TooFewPointsFindNothing) {
  const MvrpEstimator est(PaperCamera(), kPaperPitchDeg, PaperBeacons(), Options(0.3));
  Acquirer acq(PaperCamera(), kPaperPitchDeg, PaperBeacons(), AcquisitionOptions());
  auto pts = ProjectBeacons(PreContact(), PaperBeacons());
  pts.resize(3);  // three beacons: no hypothesis can be verified by a fourth
  const AcquiredEstimate a = acq.Acquire(est, pts, {}, nullptr);
  EXPECT_FALSE(a.search.found);
  EXPECT_EQ(a.estimate.status, FrameStatus::kLost);
  EXPECT_FALSE(acq.Acquire(est, {}, {}, nullptr).search.found);
}

// A planar symmetric layout: its mirrored labelling is the tanker rolled 180 deg and fits the
// image exactly. Outside the envelope (roll bound 20 deg) it is resolved; with an envelope that
// admits any attitude it must be reported, never ok.
TEST(Acquisition, TheMirrorIsResolvedByTheEnvelopeOrReported) {
  const std::vector<Eigen::Vector3d> planar = {{0, 15, 0}, {3, 7, 0},   {-3, 7, 0},  {16, -7, 0},
                                               {6, -4, 0}, {-6, -4, 0}, {-16, -7, 0}};
  const Pose truth{1.5, 70, 45, 4, 0, 0};  // off the symmetry plane: the two poses differ
  const MvrpEstimator est(PaperCamera(), kPaperPitchDeg, planar, Options(0.05));
  const auto pts = ProjectBeacons(truth, planar);

  Acquirer bounded(PaperCamera(), kPaperPitchDeg, planar, AcquisitionOptions());
  const AcquiredEstimate a = bounded.Acquire(est, pts, {}, nullptr);
  EXPECT_EQ(a.estimate.status, FrameStatus::kOk);
  EXPECT_LT(PosError(a.estimate.pose, truth), 1e-3);

  AcquisitionOptions any;
  any.attitude_max_deg = 180;
  any.elevation_min_deg = -90;
  any.elevation_max_deg = 90;
  any.azimuth_max_deg = 180;
  Acquirer open(PaperCamera(), kPaperPitchDeg, planar, any);
  const AcquiredEstimate b = open.Acquire(est, pts, {}, nullptr);
  ASSERT_TRUE(b.search.found);
  EXPECT_TRUE(b.ambiguous);
  EXPECT_EQ(b.estimate.status, FrameStatus::kAmbiguous);
  EXPECT_FALSE(UsableAsInitialValue(b.estimate.status));
}

// Distractors placed where four beacons would be under a wrong pose, beside four real beacons:
// two poses explain four points each exactly. Whichever is found, the frame is never ok.
TEST(Acquisition, ADistractorConstellationBesideTheTruthIsNeverOk) {
  const Pose truth = PreContact();
  const Pose wrong{-12, 95, 62, 6, 2, -3};
  const auto real = ProjectBeacons(truth, PaperBeacons());
  const auto fake = ProjectBeacons(wrong, PaperBeacons());
  std::vector<Eigen::Vector2d> pts = {real[0], real[3], real[5], real[6],
                                      fake[1], fake[2], fake[4], fake[6]};
  const MvrpEstimator est(PaperCamera(), kPaperPitchDeg, PaperBeacons(), Options(0.05));
  Acquirer acq(PaperCamera(), kPaperPitchDeg, PaperBeacons(), AcquisitionOptions());
  const AcquiredEstimate a = acq.Acquire(est, pts, {}, nullptr);
  EXPECT_NE(a.estimate.status, FrameStatus::kOk);
  // With the whole layout in view the truth explains more and wins, ok and right.
  pts = real;
  pts.insert(pts.end(), {fake[1], fake[2], fake[4]});
  const AcquiredEstimate b = acq.Acquire(est, pts, {}, nullptr);
  EXPECT_EQ(b.estimate.status, FrameStatus::kOk);
  EXPECT_LT(PosError(b.estimate.pose, truth), 1e-3);
}

TEST(Acquisition, AnInsAttitudeNarrowsTheEnvelope) {
  // The truth's roll is 15 deg; an INS that says 15 +- 1 keeps it, one that says 0 +- 1 rules it
  // out (the envelope alone, +-20, keeps it).
  const Pose truth{0, 70, 50, 0, 0, 15};
  const auto pts = ProjectBeacons(truth, PaperBeacons());
  const MvrpEstimator est(PaperCamera(), kPaperPitchDeg, PaperBeacons(), Options(0.05));
  Acquirer acq(PaperCamera(), kPaperPitchDeg, PaperBeacons(), AcquisitionOptions());
  AttitudePrior right;
  right.phi = 15;
  right.sigma_deg[0] = right.sigma_deg[1] = right.sigma_deg[2] = 1;
  AttitudePrior wrong = right;
  wrong.phi = 0;
  EXPECT_EQ(acq.Acquire(est, pts, {}, &right).estimate.status, FrameStatus::kOk);
  EXPECT_EQ(acq.Acquire(est, pts, {}, nullptr).estimate.status, FrameStatus::kOk);
  EXPECT_FALSE(acq.Search(pts, {}, &wrong, 0.05).found);
}

TEST(Acquisition, TheBudgetIsReportedWhenSpent) {
  AcquisitionOptions o;
  o.max_hypotheses = 5;
  o.method = AcquisitionMethod::kExhaustive;
  Acquirer acq(PaperCamera(), kPaperPitchDeg, PaperBeacons(), o);
  const AcquisitionResult r = acq.Search(ProjectBeacons(Contact(), PaperBeacons()), {}, nullptr);
  EXPECT_TRUE(r.budget_spent);
  EXPECT_EQ(r.hypotheses, 5);
}

TEST(Acquisition, TheExhaustiveReferenceFindsThePose) {
  AcquisitionOptions o;
  o.method = AcquisitionMethod::kExhaustive;
  o.max_hypotheses = 10000000;
  const MvrpEstimator est(PaperCamera(), kPaperPitchDeg, PaperBeacons(), Options(0.05));
  Acquirer acq(PaperCamera(), kPaperPitchDeg, PaperBeacons(), o);
  std::mt19937 rng(3);
  auto pts = AddNoise(ProjectBeacons(Contact(), PaperBeacons()), 0.05, &rng);
  pts.emplace_back(100, 100);
  pts.emplace_back(300, 50);
  const AcquiredEstimate a = acq.Acquire(est, pts, {}, nullptr);
  EXPECT_EQ(a.estimate.status, FrameStatus::kOk);
  EXPECT_LT(PosError(a.estimate.pose, Contact()), 0.05);
  // Every triple of 9 points against every ordered triple of 7 beacons: 84 * 210.
  EXPECT_EQ(a.search.hypotheses, 84 * 210);
}

TEST(AcquisitionOptions, EveryRangeIsChecked) {
  const AcquisitionOptions defaults;
  EXPECT_EQ(defaults.Check(), "");
  for (const auto& [key, value] : AcquisitionOptionValues(defaults)) {
    AcquisitionOptions o;
    const std::string e = SetAcquisitionOption(&o, key, -1e9);
    EXPECT_NE(e.find(key), std::string::npos) << key << ": " << e;
    EXPECT_EQ(AcquisitionOptionValues(o).at(key), value) << key;  // unchanged on error
  }
  AcquisitionOptions o;
  EXPECT_NE(SetAcquisitionOption(&o, "no_such_key", 1).find("no_such_key"), std::string::npos);
  EXPECT_NE(SetAcquisitionOption(&o, "max_candidates", 2.5), "");  // whole numbers
  o.range_min_m = 600;
  EXPECT_NE(o.Check().find("range_min_m < range_max_m"), std::string::npos);
  std::string err;
  Acquirer refused(PaperCamera(), kPaperPitchDeg, PaperBeacons(), o, &err);
  EXPECT_NE(err, "");
  EXPECT_FALSE(refused.Search(ProjectBeacons(Contact(), PaperBeacons()), {}, nullptr).found);
  AcquisitionMethod m;
  EXPECT_EQ(ParseAcquisitionMethod("exhaustive", &m), "");
  EXPECT_EQ(m, AcquisitionMethod::kExhaustive);
  EXPECT_NE(ParseAcquisitionMethod("ransac", &m), "");
}

}  // namespace
}  // namespace mvrp
