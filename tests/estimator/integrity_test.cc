// Integrity (estimator/integrity.h): chi-square quantiles, the residual test and protection levels
// on fault-free noise, and synthetic faults: a wrong correspondence, a biased point, a symmetric
// pair of wrong points, three pairs (exactly determined), collinear beacons; exclusion recovering
// the right pose.
#include "estimator/integrity.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "estimator/lm_pose.h"
#include "estimator/mvrp.h"
#include "paper_scene.h"

namespace mvrp {
namespace {

using testing::Contact;
using testing::kPaperPitchDeg;
using testing::PaperBeacons;
using testing::PaperCamera;
using testing::PreContact;
using testing::ProjectBeacons;

std::vector<Match> AllPairs(int n) {
  std::vector<Match> pairs;
  for (int i = 0; i < n; ++i) pairs.push_back(Match{i, i, 0.0});
  return pairs;
}

// The LM re-solve the estimator uses for exclusion.
SubsetSolver LmSolver(const std::vector<Eigen::Vector2d>& uv) {
  return [uv](const std::vector<Match>& subset, Pose* p) {
    Pose next = *p;
    if (!SolveLmPose(PaperCamera(), kPaperPitchDeg, PaperBeacons(), uv, subset, *p, {}, &next))
      return false;
    *p = next;
    return true;
  };
}

double PositionError(const Pose& a, const Pose& b) {
  return Eigen::Vector3d(a.x - b.x, a.y - b.y, a.z - b.z).norm();
}

TEST(ChiSquare, QuantilesMatchReferenceValues) {
  // scipy.stats.chi2.ppf(p, k).
  const struct {
    double p;
    int k;
    double x;
  } ref[] = {{0.95, 1, 3.841458820694124},   {0.999, 1, 10.827566170662733},
             {0.95, 2, 5.991464547107979},   {0.999, 3, 16.26623619623813},
             {0.9995, 3, 17.72999622894616}, {0.99, 10, 23.209251158954356},
             {0.5, 4, 3.3566939800333224},   {0.001, 2, 0.002001000667167068},
             {0.999, 8, 26.12448155837614},  {1 - 1e-9, 5, 50.69219376151919},
             {0.3, 1, 0.14847186183254538}};
  for (const auto& r : ref) {
    EXPECT_NEAR(ChiSquareQuantile(r.p, r.k), r.x, 1e-9 * r.x) << r.p << " " << r.k;
    EXPECT_NEAR(ChiSquareCdf(r.x, r.k), r.p, 1e-12) << r.p << " " << r.k;
  }
  for (double x : {0.1, 1.0, 3.0, 10.0})
    EXPECT_NEAR(RegularizedGammaP(1.0, x), 1 - std::exp(-x), 1e-14);
  EXPECT_TRUE(std::isnan(ChiSquareQuantile(1.0, 3)));
  EXPECT_TRUE(std::isnan(ChiSquareQuantile(0.5, 0)));
}

TEST(Integrity, OptionsCheck) {
  IntegrityOptions o;
  EXPECT_EQ(o.Check(), "");
  o.sigma_px = 0;
  EXPECT_NE(o.Check().find("sigma_px"), std::string::npos);
  o = IntegrityOptions{};
  o.integrity_risk = 1;
  EXPECT_NE(o.Check().find("integrity_risk"), std::string::npos);
}

TEST(Integrity, MirrorPairsOfThePaperLayout) {
  EXPECT_EQ(MirrorPairs(PaperBeacons()),
            (std::vector<std::pair<int, int>>{{1, 2}, {3, 6}, {4, 5}}));
}

// Fault-free Gaussian pixel noise at the nominal sigma: the test's false alarms and the
// protection levels' exceedances stay near their probabilities (1e-3 each; 2000 trials, so about
// 2 expected; 8 or more would have probability < 1e-3).
TEST(Integrity, FaultFreeNoiseRarelyFailsAndStaysWithinTheProtectionLevels) {
  const double sigma = 0.5;
  IntegrityOptions o;
  o.sigma_px = sigma;
  std::mt19937 rng(11);
  int false_alarms = 0, beyond_pl = 0, trials = 0;
  double chi2_sum = 0;
  for (const Pose& truth : {PreContact(), Contact()}) {
    for (int t = 0; t < 1000; ++t, ++trials) {
      const auto uv = testing::AddNoise(ProjectBeacons(truth, PaperBeacons()), sigma, &rng);
      Pose est = truth;
      ASSERT_TRUE(LmSolver(uv)(AllPairs(7), &est));
      const IntegrityResult r =
          EvaluateIntegrity(PaperCamera(), kPaperPitchDeg, PaperBeacons(), uv, AllPairs(7), est, o);
      ASSERT_TRUE(r.has_covariance);
      EXPECT_EQ(r.dof, 8);
      chi2_sum += r.chi2;
      false_alarms += !r.passed;
      Eigen::Matrix<double, 6, 1> e = est.Vector() - truth.Vector();
      beyond_pl += e.head<3>().norm() > r.pl_pos_m || e.tail<3>().norm() > r.pl_att_deg;
    }
  }
  EXPECT_LT(false_alarms, 8);
  EXPECT_LT(beyond_pl, 8);
  EXPECT_NEAR(chi2_sum / trials, 8.0, 0.5);  // E[chi2(8)] = 8
}

// The LM re-solve with per-point covariances (whitenings).
SubsetSolver WeightedSolver(const std::vector<Eigen::Vector2d>& uv, const PointWhitenings& w) {
  return [uv, w](const std::vector<Match>& subset, Pose* p) {
    Pose next = *p;
    if (!SolveLmPose(PaperCamera(), kPaperPitchDeg, PaperBeacons(), uv, subset, *p, {}, &next,
                     nullptr, &w))
      return false;
    *p = next;
    return true;
  };
}

// Per-point covariances of sigma² I give the sigma_px test and covariance; anisotropic ones give
// the statistic sum r^T C^-1 r computed here from the residuals.
TEST(Integrity, WhitenedResidualsAndCovariance) {
  std::mt19937 rng(5);
  const auto uv = testing::AddNoise(ProjectBeacons(Contact(), PaperBeacons()), 0.4, &rng);
  IntegrityOptions o;
  o.sigma_px = 0.4;
  Pose est = Contact();
  ASSERT_TRUE(LmSolver(uv)(AllPairs(7), &est));
  const IntegrityResult plain =
      EvaluateIntegrity(PaperCamera(), kPaperPitchDeg, PaperBeacons(), uv, AllPairs(7), est, o);
  const PointCovariances iso(7, 0.16 * Eigen::Matrix2d::Identity());
  const PointWhitenings w_iso = WhitenPoints(iso, 1.0);
  const IntegrityResult same = EvaluateIntegrity(PaperCamera(), kPaperPitchDeg, PaperBeacons(), uv,
                                                 AllPairs(7), est, o, &w_iso);
  EXPECT_NEAR(same.chi2, plain.chi2, 1e-9 * plain.chi2);
  EXPECT_LT((same.cov - plain.cov).norm(), 1e-9 * plain.cov.norm());
  EXPECT_NEAR(same.pl_pos_m, plain.pl_pos_m, 1e-9);

  PointCovariances aniso;
  for (int i = 0; i < 7; ++i) {
    Eigen::Matrix2d c;
    c << 0.04 * (i + 1), 0.01 * i, 0.01 * i, 0.09;
    aniso.push_back(c);
  }
  const PointWhitenings w = WhitenPoints(aniso, 1.0);
  Pose west = Contact();
  ASSERT_TRUE(WeightedSolver(uv, w)(AllPairs(7), &west));
  const IntegrityResult r = EvaluateIntegrity(PaperCamera(), kPaperPitchDeg, PaperBeacons(), uv,
                                              AllPairs(7), west, o, &w);
  const auto proj = ProjectBeacons(west, PaperBeacons());
  double t = 0;
  for (int i = 0; i < 7; ++i) {
    const Eigen::Vector2d e = proj[i] - uv[i];
    t += e.dot(aniso[i].inverse() * e);
  }
  EXPECT_NEAR(r.chi2, t, 1e-9 * t);
  // The weighted solution is the minimum of that statistic: the unweighted one scores higher.
  const IntegrityResult at_plain =
      EvaluateIntegrity(PaperCamera(), kPaperPitchDeg, PaperBeacons(), uv, AllPairs(7), est, o, &w);
  EXPECT_LT(r.chi2, at_plain.chi2);
}

// After exclusion the protection level covers the case that the wrong pair was excluded: over
// faults of 1.5 to 4 sigma on a random beacon with noise, every exclusion that removed another
// beacon than the faulty one is either not passed or has its true error within the protection
// level, and some of those errors exceed the chosen subset's own fault-free level (which alone
// would have been an HMI).
TEST(Integrity, AWrongExclusionIsStillBounded) {
  const double sigma = 1.0;
  IntegrityOptions o;
  o.sigma_px = sigma;
  o.alert_limit_m = 1e9;
  o.alert_limit_deg = 1e9;
  o.fault_pl = false;  // the bound after exclusion alone
  std::mt19937 rng(21);
  std::uniform_int_distribution<int> which(0, 6);
  std::uniform_real_distribution<double> size(1.5, 4.0), angle(0, 2 * kPi);
  int wrong = 0, wrong_beyond_own = 0, wrong_beyond_pl = 0, exclusions = 0;
  for (int t = 0; t < 3000; ++t) {
    auto uv = testing::AddNoise(ProjectBeacons(Contact(), PaperBeacons()), sigma, &rng);
    const int k = which(rng);
    const double a = angle(rng), m = size(rng) * sigma;
    uv[k] += m * Eigen::Vector2d(std::cos(a), std::sin(a));
    std::vector<Match> pairs = AllPairs(7);
    Pose est = Contact();
    ASSERT_TRUE(LmSolver(uv)(pairs, &est));
    const IntegrityResult r = CheckIntegrity(PaperCamera(), kPaperPitchDeg, PaperBeacons(), uv, o,
                                             LmSolver(uv), &pairs, &est);
    if (r.excluded.empty() || r.verdict != IntegrityVerdict::kPassed) continue;
    ++exclusions;
    if (r.excluded[0].beacon == k) continue;
    ++wrong;
    const double e = PositionError(est, Contact());
    wrong_beyond_own += e > r.pl_pos_fault_free_m;
    wrong_beyond_pl += e > r.pl_pos_m;
  }
  EXPECT_GT(exclusions, 100);
  EXPECT_GT(wrong, 10) << "the case this bound is for must occur";
  EXPECT_GT(wrong_beyond_own, 0) << "the subset's own level alone would not have held";
  EXPECT_LE(wrong_beyond_pl, wrong / 100) << "of " << wrong;
}

// One wrong correspondence: beacon 3's point belongs elsewhere (12 px off). The test fails, the
// exclusion removes exactly that pair, and the re-solved pose is the truth's.
TEST(Integrity, WrongCorrespondenceIsDetectedAndExcluded) {
  IntegrityOptions o;
  o.sigma_px = 0.3;
  auto uv = ProjectBeacons(Contact(), PaperBeacons());
  uv[3] += Eigen::Vector2d(12, -5);
  std::vector<Match> pairs = AllPairs(7);
  Pose est = Contact();
  ASSERT_TRUE(LmSolver(uv)(pairs, &est));
  EXPECT_GT(PositionError(est, Contact()), 0.1) << "the fault moves the fit";
  const IntegrityResult before =
      EvaluateIntegrity(PaperCamera(), kPaperPitchDeg, PaperBeacons(), uv, pairs, est, o);
  EXPECT_FALSE(before.passed);
  EXPECT_EQ(before.verdict, IntegrityVerdict::kInconsistent);
  const IntegrityResult r = CheckIntegrity(PaperCamera(), kPaperPitchDeg, PaperBeacons(), uv, o,
                                           LmSolver(uv), &pairs, &est);
  EXPECT_EQ(r.verdict, IntegrityVerdict::kPassed);
  ASSERT_EQ(r.excluded.size(), 1u);
  EXPECT_EQ(r.excluded[0].beacon, 3);
  EXPECT_EQ(pairs.size(), 6u);
  EXPECT_EQ(r.dof, 6);
  EXPECT_LT(testing::MaxError(est, Contact()), 1e-6);
}

// A biased point that survives the §4.2 elimination (4 px off, inside T1 = 5 px): through the
// whole estimator, the frame is ok after excluding it; with the paper's rule it is ok with the
// bias in the pose; with exclusion off it is inconsistent.
TEST(Integrity, BiasedPointThroughTheEstimator) {
  auto uv = ProjectBeacons(Contact(), PaperBeacons());
  uv[5] += Eigen::Vector2d(4, 0);
  MvrpOptions o;
  o.sigma_px = 0.3;
  const auto estimate = [&](const MvrpOptions& opts) {
    return MvrpEstimator(PaperCamera(), kPaperPitchDeg, PaperBeacons(), opts)
        .Estimate(uv, testing::Offset(Contact(), 0.2, 0.3, -0.2, 0.3, -0.3, 0.2));
  };
  const FrameEstimate f = estimate(o);
  EXPECT_EQ(f.status, FrameStatus::kOk);
  ASSERT_EQ(f.integrity.excluded.size(), 1u);
  EXPECT_EQ(f.integrity.excluded[0].beacon, 5);
  EXPECT_EQ(f.pairs.size(), 6u);
  EXPECT_LT(testing::MaxError(f.pose, Contact()), 1e-6);

  MvrpOptions paper = o;
  paper.integrity = false;
  const FrameEstimate g = estimate(paper);
  EXPECT_EQ(g.status, FrameStatus::kOk);
  EXPECT_TRUE(g.integrity.excluded.empty());
  EXPECT_FALSE(g.integrity.passed) << "the columns still say what the test would";
  EXPECT_GT(testing::MaxError(g.pose, Contact()), 0.01);

  MvrpOptions no_exclusion = o;
  no_exclusion.monitor.exclusion = false;
  EXPECT_EQ(estimate(no_exclusion).status, FrameStatus::kInconsistent);

  // The same through solvePnP on given pairs.
  const FrameEstimate p = SolvePnpEstimate(PaperCamera(), kPaperPitchDeg, PaperBeacons(), uv,
                                           AllPairs(7), Contact(), o);
  EXPECT_EQ(p.status, FrameStatus::kOk);
  ASSERT_EQ(p.integrity.excluded.size(), 1u);
  EXPECT_EQ(p.integrity.excluded[0].beacon, 5);
  EXPECT_LT(testing::MaxError(p.pose, Contact()), 1e-4);
}

// A symmetric pair of wrong points: the mirror beacons 4 and 5 both 3 px outward (as a rim
// detection on both sides would be). Leaving out one pair cannot pass; leaving out the mirror
// pair recovers the truth. At sigma 0.3 px another mirror pair's subset passes too, 2 m away: the
// data admit both, so the bound after exclusion (integrity.h) makes the frame unavailable; at 0.1
// px only the right subset passes and the frame is ok.
TEST(Integrity, SymmetricPairOfWrongPointsIsExcludedTogether) {
  for (double sigma : {0.3, 0.1}) {
    IntegrityOptions o;
    o.sigma_px = sigma;
    auto uv = ProjectBeacons(Contact(), PaperBeacons());
    const double du = uv[4].x() > uv[5].x() ? 3 : -3;
    uv[4].x() += du;
    uv[5].x() -= du;
    std::vector<Match> pairs = AllPairs(7);
    Pose est = Contact();
    ASSERT_TRUE(LmSolver(uv)(pairs, &est));
    const IntegrityResult r = CheckIntegrity(PaperCamera(), kPaperPitchDeg, PaperBeacons(), uv, o,
                                             LmSolver(uv), &pairs, &est);
    ASSERT_EQ(r.excluded.size(), 2u);
    EXPECT_EQ(r.excluded[0].beacon, 4);
    EXPECT_EQ(r.excluded[1].beacon, 5);
    EXPECT_EQ(r.subsets_tried, 7 + 3) << "every single, then the three mirror pairs";
    EXPECT_LT(testing::MaxError(est, Contact()), 1e-6);
    if (sigma == 0.3) {
      EXPECT_EQ(r.exclusion_candidates, 2);
      EXPECT_GT(r.pl_pos_m, o.alert_limit_m);
      EXPECT_EQ(r.verdict, IntegrityVerdict::kUnavailable);
    } else {
      EXPECT_EQ(r.exclusion_candidates, 1);
      EXPECT_EQ(r.verdict, IntegrityVerdict::kPassed);
    }
  }
}

TEST(Integrity, ThreePairsAreUnchecked) {
  const auto all = ProjectBeacons(Contact(), PaperBeacons());
  std::vector<Eigen::Vector2d> three = {all[0], all[4], all[5]};
  three[0] += Eigen::Vector2d(0, 3);  // a wrong point the exact fit absorbs
  const std::vector<Eigen::Vector3d> beacons = PaperBeacons();
  MvrpOptions o;
  o.sigma_px = 0.5;
  const std::vector<Eigen::Vector3d> used = {beacons[0], beacons[4], beacons[5]};
  const FrameEstimate f =
      MvrpEstimator(PaperCamera(), kPaperPitchDeg, used, o).Estimate(three, Contact());
  EXPECT_EQ(f.status, FrameStatus::kUnchecked);
  EXPECT_EQ(f.integrity.dof, 0);
  EXPECT_LT(f.reproj_rms_px, 1e-6) << "exactly determined: fits anything";
  o.integrity = false;
  EXPECT_EQ(MvrpEstimator(PaperCamera(), kPaperPitchDeg, used, o).Estimate(three, Contact()).status,
            FrameStatus::kOk);
}

// Collinear beacons: four beacons on one line leave the roll about it undetermined (J^T J is
// singular): no covariance, unchecked, never ok; nearly collinear ones give a protection level
// beyond the alert limit: unavailable.
TEST(Integrity, CollinearBeaconsAreNeverOk) {
  IntegrityOptions o;
  o.sigma_px = 0.5;
  for (const double offset : {0.0, 0.05}) {
    const std::vector<Eigen::Vector3d> line = {
        {0, 12, 0}, {offset, 4, 0}, {-offset, -4, 0}, {0, -12, 0}};
    const auto uv = ProjectBeacons(Contact(), line);
    const IntegrityResult r =
        EvaluateIntegrity(PaperCamera(), kPaperPitchDeg, line, uv, AllPairs(4), Contact(), o);
    EXPECT_NE(r.verdict, IntegrityVerdict::kPassed) << offset;
    if (offset == 0) {
      EXPECT_FALSE(r.has_covariance);
      EXPECT_EQ(r.verdict, IntegrityVerdict::kUnchecked);
    } else {
      EXPECT_EQ(r.verdict, IntegrityVerdict::kUnavailable);
      EXPECT_GT(r.pl_att_deg, o.alert_limit_deg);
    }
  }
}

// Three collinear pairs (fast's frame 68 has three nearly collinear fuselage beacons): no degrees
// of freedom and a singular J^T J: unchecked, without a covariance.
TEST(Integrity, ThreeCollinearPairsAreUnchecked) {
  IntegrityOptions o;
  o.sigma_px = 0.5;
  const std::vector<Eigen::Vector3d> line = {{0, 12, 0}, {0, 2, 0}, {0, -9, 0}};
  const auto uv = ProjectBeacons(Contact(), line);
  std::vector<Match> pairs = AllPairs(3);
  Pose est = Contact();
  const IntegrityResult r =
      CheckIntegrity(PaperCamera(), kPaperPitchDeg, line, uv, o, LmSolver(uv), &pairs, &est);
  EXPECT_EQ(r.dof, 0);
  EXPECT_FALSE(r.passed);
  EXPECT_FALSE(r.has_covariance);
  EXPECT_EQ(r.verdict, IntegrityVerdict::kUnchecked);
  EXPECT_EQ(r.subsets_tried, 0);
}

// A passing test with a large nominal noise: the protection level exceeds the alert limit.
TEST(Integrity, LargeNoiseIsUnavailable) {
  IntegrityOptions o;
  o.sigma_px = 5;
  const auto uv = ProjectBeacons(PreContact(), PaperBeacons());
  const IntegrityResult r = EvaluateIntegrity(PaperCamera(), kPaperPitchDeg, PaperBeacons(), uv,
                                              AllPairs(7), PreContact(), o);
  EXPECT_TRUE(r.passed);
  EXPECT_EQ(r.verdict, IntegrityVerdict::kUnavailable);
  EXPECT_GT(r.pl_pos_m, o.alert_limit_m);
  // PL scales with sigma.
  o.sigma_px = 2.5;
  EXPECT_NEAR(EvaluateIntegrity(PaperCamera(), kPaperPitchDeg, PaperBeacons(), uv, AllPairs(7),
                                PreContact(), o)
                      .pl_pos_m *
                  2,
              r.pl_pos_m, 1e-9);
}

// Four pairs, one biased: the test fails and exclusion needs N >= 5: inconsistent.
TEST(Integrity, FourPairsWithAFaultAreInconsistent) {
  IntegrityOptions o;
  o.sigma_px = 0.3;
  auto uv = ProjectBeacons(Contact(), PaperBeacons());
  uv[1] += Eigen::Vector2d(0, 4);
  std::vector<Match> pairs = {{0, 0, 0}, {1, 1, 0}, {3, 3, 0}, {6, 6, 0}};
  Pose est = Contact();
  ASSERT_TRUE(LmSolver(uv)(pairs, &est));
  const IntegrityResult r = CheckIntegrity(PaperCamera(), kPaperPitchDeg, PaperBeacons(), uv, o,
                                           LmSolver(uv), &pairs, &est);
  EXPECT_EQ(r.verdict, IntegrityVerdict::kInconsistent);
  EXPECT_EQ(r.subsets_tried, 0);
  EXPECT_EQ(pairs.size(), 4u);
}

}  // namespace
}  // namespace mvrp
