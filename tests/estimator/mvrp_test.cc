#include "estimator/mvrp.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <random>
#include <tuple>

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

// These tests check the §4 method with the paper's status rule (ok, lost, diverged);
// integrity_test.cc checks the integrity rule.
MvrpOptions PaperRule() {
  MvrpOptions o;
  o.integrity = false;
  return o;
}

MvrpEstimator PaperEstimator(const MvrpOptions& o = PaperRule()) {
  return MvrpEstimator(PaperCamera(), kPaperPitchDeg, PaperBeacons(), o);
}

TEST(MvrpEstimator, ExactPointsFromPerturbedStartConvergeToTruth) {
  const auto est = PaperEstimator();
  for (const Pose& truth : {PreContact(), Contact()}) {
    const auto uv = testing::ProjectBeacons(truth, PaperBeacons());
    for (double s : {1.0, -1.0}) {
      const Pose start = Offset(truth, s, -s, s, s, -s, s);
      const FrameEstimate f = est.Estimate(uv, start);
      EXPECT_EQ(f.status, FrameStatus::kOk);
      EXPECT_LT(MaxError(f.pose, truth), 1e-6);
      EXPECT_EQ(f.pairs.size(), 7u);
      EXPECT_TRUE(f.rejected.empty());
      EXPECT_LT(f.reproj_rms_px, 1e-6);
      EXPECT_GE(f.iterations, 2);  // at least one solve and one pass that confirms it
      EXPECT_LT(f.iterations, MvrpOptions{}.max_iterations);
      EXPECT_GE(f.t_match_ms, 0.0);
      EXPECT_GE(f.t_lm_ms, 0.0);
      for (const Match& m : f.pairs) EXPECT_EQ(m.beacon, m.point);
    }
  }
}

// Beacon 4 is not extracted; a spurious point lies 12 px from where it projects and another 4 px
// from beacon 1's point. Matching pairs beacon 4 with the spurious point; elimination removes it.
TEST(MvrpEstimator, WrongPairFromMissingBeaconIsEliminated) {
  const Pose truth = PreContact();
  auto uv = testing::ProjectBeacons(truth, PaperBeacons());
  const Eigen::Vector2d beacon4 = uv[4];
  std::vector<Eigen::Vector2d> extracted;
  std::vector<int> beacon_of_point;
  for (int i = 0; i < 7; ++i) {
    if (i == 4) continue;
    extracted.push_back(uv[i]);
    beacon_of_point.push_back(i);
  }
  extracted.push_back(beacon4 + Eigen::Vector2d(12, 0));
  const int spurious = static_cast<int>(extracted.size()) - 1;
  extracted.push_back(uv[1] + Eigen::Vector2d(0, 4));
  beacon_of_point.push_back(-1);
  beacon_of_point.push_back(-1);

  const Pose start = Offset(truth, 0.2, -0.2, 0.2, 0.2, -0.2, 0.2);
  const FrameEstimate f = PaperEstimator().Estimate(extracted, start);
  ASSERT_EQ(f.status, FrameStatus::kOk);
  EXPECT_LT(MaxError(f.pose, truth), 1e-6);
  ASSERT_EQ(f.pairs.size(), 6u);
  for (const Match& m : f.pairs) EXPECT_EQ(beacon_of_point[m.point], m.beacon);
  ASSERT_EQ(f.rejected.size(), 1u);
  EXPECT_EQ(f.rejected[0].beacon, 4);
  EXPECT_EQ(f.rejected[0].point, spurious);
  EXPECT_NEAR(f.rejected[0].distance_px, 12.0, 1e-3);

  // Without elimination (T1 out of reach) the wrong pair stays and biases the pose.
  MvrpOptions no_elimination = PaperRule();
  no_elimination.t1_px = 1e6;
  const FrameEstimate g = PaperEstimator(no_elimination).Estimate(extracted, start);
  EXPECT_EQ(g.pairs.size(), 7u);
  EXPECT_GT(MaxError(g.pose, truth), 1e-2);
  // The integrity rule's exclusion removes it instead.
  no_elimination.integrity = true;
  // Exact points; 1 px would put the (single-fault) PL beyond the limit here.
  no_elimination.sigma_px = 0.1;
  const FrameEstimate h = PaperEstimator(no_elimination).Estimate(extracted, start);
  EXPECT_EQ(h.status, FrameStatus::kOk);
  ASSERT_EQ(h.integrity.excluded.size(), 1u);
  EXPECT_EQ(h.integrity.excluded[0].beacon, 4);
  EXPECT_LT(MaxError(h.pose, truth), 1e-6);
}

TEST(MvrpEstimator, TwoSurvivingPairsIsLostAndCarriesInitialForward) {
  const Pose truth = Contact();
  const auto uv = testing::ProjectBeacons(truth, PaperBeacons());
  const Pose start = Offset(truth, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3);
  const FrameEstimate f = PaperEstimator().Estimate({uv[0], uv[3]}, start);
  EXPECT_EQ(f.status, FrameStatus::kLost);
  EXPECT_EQ(f.pose.Vector(), start.Vector());
  EXPECT_EQ(f.pairs.size(), 2u);
  EXPECT_STREQ(ToString(f.status), "lost");

  // Three points that pair with three beacons: estimable (from a closer start, so that the three
  // initial distances stay within T1 of each other).
  const FrameEstimate g =
      PaperEstimator().Estimate({uv[0], uv[3], uv[6]}, Offset(truth, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1));
  EXPECT_EQ(g.status, FrameStatus::kOk);
  EXPECT_LT(MaxError(g.pose, truth), 1e-6);
}

// Capture range of the paper's method. Mutual nearest-neighbour matching needs the initial
// projections within about half a beacon spacing of their images: beacons 2 and 3 are 5.4 m apart,
// ~50 px at contact range. A 5 m error along the line of sight mostly scales the image and is
// caught; 5 m across it is not (see CaptureRangeIsLimitedAcrossTheLineOfSight).
TEST(MvrpEstimator, StartFiveMetresFiveDegreesOffConverges) {
  const auto est = PaperEstimator();
  for (const Pose& truth : {PreContact(), Contact()}) {
    const auto uv = testing::ProjectBeacons(truth, PaperBeacons());
    for (double dy : {-5.0, 5.0}) {
      for (int axis = 0; axis < 3; ++axis) {
        // At contact, 5 m in range with 5 deg of pitch (theta) is beyond the capture range.
        if (truth.y == Contact().y && axis == 1) continue;
        for (double deg : {-5.0, 5.0}) {
          double a[3] = {0, 0, 0};
          a[axis] = deg;
          const Pose start = Offset(truth, 0, dy, 0, a[0], a[1], a[2]);
          const FrameEstimate f = est.Estimate(uv, start);
          EXPECT_EQ(f.status, FrameStatus::kOk) << "start " << start.Vector().transpose();
          EXPECT_LT(MaxError(f.pose, truth), 1e-6) << "start " << start.Vector().transpose();
        }
      }
    }
  }
}

// In every direction (26 position directions x 6 single-axis rotations): 3 m and 3 deg at
// pre-contact, 1 m and 1 deg at contact.
TEST(MvrpEstimator, ConvergesFromEveryDirectionWithinTheCaptureRange) {
  const auto est = PaperEstimator();
  for (const auto& [truth, metres, degrees] : std::vector<std::tuple<Pose, double, double>>{
           {PreContact(), 3.0, 3.0}, {Contact(), 1.0, 1.0}}) {
    const auto uv = testing::ProjectBeacons(truth, PaperBeacons());
    for (int i = 0; i < 27; ++i) {
      Eigen::Vector3d dir(i % 3 - 1, (i / 3) % 3 - 1, i / 9 - 1);
      if (dir.isZero()) continue;
      dir = metres * dir.normalized();
      for (int axis = 0; axis < 3; ++axis) {
        for (double sign : {-1.0, 1.0}) {
          double a[3] = {0, 0, 0};
          a[axis] = sign * degrees;
          const Pose start = Offset(truth, dir.x(), dir.y(), dir.z(), a[0], a[1], a[2]);
          const FrameEstimate f = est.Estimate(uv, start);
          EXPECT_EQ(f.status, FrameStatus::kOk) << "start " << start.Vector().transpose();
          EXPECT_LT(MaxError(f.pose, truth), 1e-6) << "start " << start.Vector().transpose();
        }
      }
    }
  }
}

// A known limitation, pinned so that a change to it is noticed: 5 m sideways at contact range
// shifts the image by ~48 px, the matching pairs beacons with their neighbours' images and the
// elimination leaves fewer than 3 pairs. The result is "lost" (initial carried forward), not a
// wrong "ok".
TEST(MvrpEstimator, CaptureRangeIsLimitedAcrossTheLineOfSight) {
  const auto est = PaperEstimator();
  const Pose truth = Contact();
  const auto uv = testing::ProjectBeacons(truth, PaperBeacons());
  for (double dx : {-5.0, 5.0}) {
    const Pose start = Offset(truth, dx, 0, 0, 0, 0, 0);
    const FrameEstimate f = est.Estimate(uv, start);
    EXPECT_EQ(f.status, FrameStatus::kLost);
    EXPECT_EQ(f.pose.Vector(), start.Vector());
  }
}

// Far starts (30 m, up to 20 deg): converging to the truth is a > 10 m step (diverged by the
// default bound); a wrong minimum with redundant pairs (N_M >= 4) is caught by the RMS or step
// bounds. KNOWN LIMITATION: with exactly 3 pairs the fit is exactly determined (P3P), its RMS is 0
// whatever the correspondences, and a wrong-correspondence solution within the step bounds reads
// "ok"; such results are counted here, not asserted away (about 0.5% of far starts).
TEST(MvrpEstimator, FarStartIsNeverOkWithAWrongPoseWhenOverdetermined) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1, 1);
  const auto est = PaperEstimator();
  int ok_wrong_three_pairs = 0, not_ok = 0;
  for (const Pose& truth : {PreContact(), Contact()}) {
    const auto uv = testing::ProjectBeacons(truth, PaperBeacons());
    for (int trial = 0; trial < 200; ++trial) {
      Eigen::Vector3d dir(unit(rng), unit(rng), unit(rng));
      dir = 30.0 * dir.normalized();
      const Pose start =
          Offset(truth, dir.x(), dir.y(), dir.z(), 20 * unit(rng), 20 * unit(rng), 20 * unit(rng));
      const FrameEstimate f = est.Estimate(uv, start);
      if (f.status == FrameStatus::kLost) {
        EXPECT_EQ(f.pose.Vector(), start.Vector());
      }
      if (f.status != FrameStatus::kOk) {
        ++not_ok;
        continue;
      }
      if (f.pairs.size() == 3) {
        ok_wrong_three_pairs += MaxError(f.pose, truth) > 1e-3;
        continue;
      }
      EXPECT_LT(MaxError(f.pose, truth), 1e-3) << "start " << start.Vector().transpose();
    }
  }
  EXPECT_GT(not_ok, 350);  // nearly all far starts are lost or diverged
  // The known limitation stays rare: at most 2% of the 400 far starts (measured: see below).
  RecordProperty("ok_wrong_three_pairs", ok_wrong_three_pairs);
  EXPECT_LE(ok_wrong_three_pairs, 8);
  std::printf("far starts: %d not ok, %d ok and wrong with 3 pairs\n", not_ok,
              ok_wrong_three_pairs);
}

// With the step bounds opened up, the RMS bound alone has to catch wrong minima; it catches those
// that fit badly but not all (wrong correspondences of a near-symmetric beacon layout can fit to
// ~1-3 px). Pinned: the RMS bound is applied (every "ok" has RMS <= diverged_rms_px).
TEST(MvrpEstimator, RmsBoundAppliesWithOpenStepBounds) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> unit(-1, 1);
  MvrpOptions o = PaperRule();
  o.diverged_step_m = 1e3;
  o.diverged_step_deg = 180;
  const auto est = PaperEstimator(o);
  int diverged = 0, ok = 0;
  for (const Pose& truth : {PreContact(), Contact()}) {
    const auto uv = testing::ProjectBeacons(truth, PaperBeacons());
    for (int trial = 0; trial < 200; ++trial) {
      Eigen::Vector3d dir(unit(rng), unit(rng), unit(rng));
      dir = 30.0 * dir.normalized();
      const Pose start =
          Offset(truth, dir.x(), dir.y(), dir.z(), 20 * unit(rng), 20 * unit(rng), 20 * unit(rng));
      const FrameEstimate f = est.Estimate(uv, start);
      if (f.status == FrameStatus::kDiverged) ++diverged;
      if (f.status != FrameStatus::kOk) continue;
      ++ok;
      // The RMS of the final pairs at the returned pose, recomputed here from the projections.
      const auto at = testing::ProjectBeacons(f.pose, PaperBeacons());
      double sq = 0;
      for (const Match& m : f.pairs) sq += (uv[m.point] - at[m.beacon]).squaredNorm();
      ASSERT_FALSE(f.pairs.empty());
      EXPECT_LE(std::sqrt(sq / f.pairs.size()), o.diverged_rms_px + 1e-9);
    }
  }
  RecordProperty("diverged", diverged);
  std::printf("open step bounds: %d ok, %d diverged of 400\n", ok, diverged);
  // Some far starts do converge (8 of 400 when measured; the rest are lost at matching), so the
  // checks above ran.
  EXPECT_GT(ok, 0);
}

TEST(MvrpEstimator, DivergedReportsTheSolversPose) {
  // Converging to the truth from 0.6 m away exceeds diverged_step_m = 0.5: status diverged, the
  // pose is still the solver's (here the truth), not the initial value.
  const Pose truth = Contact();
  const auto uv = testing::ProjectBeacons(truth, PaperBeacons());
  MvrpOptions o = PaperRule();
  o.diverged_step_m = 0.5;
  const Pose start = Offset(truth, 0.6, 0, 0, 0, 0, 0);
  const FrameEstimate f = PaperEstimator(o).Estimate(uv, start);
  EXPECT_EQ(f.status, FrameStatus::kDiverged);
  EXPECT_STREQ(ToString(f.status), "diverged");
  EXPECT_LT(MaxError(f.pose, truth), 1e-6);
  o = MvrpOptions{};
  o.diverged_step_deg = 0.5;
  const FrameEstimate g = PaperEstimator(o).Estimate(uv, Offset(truth, 0, 0, 0, 0, 0.6, 0));
  EXPECT_EQ(g.status, FrameStatus::kDiverged);
  // An RMS bound below what noise gives.
  std::mt19937 rng(3);
  o = MvrpOptions{};
  o.diverged_rms_px = 0.05;
  const FrameEstimate h = PaperEstimator(o).Estimate(testing::AddNoise(uv, 0.5, &rng),
                                                     Offset(truth, 0.1, 0, 0, 0, 0, 0));
  EXPECT_EQ(h.status, FrameStatus::kDiverged);
  EXPECT_GT(h.reproj_rms_px, 0.05);
  EXPECT_STREQ(ToString(FrameStatus::kOk), "ok");
}

// The paper's trajectory (§5.1): 71 frames from (0,80,60) to (0,45,25), chained from the previous
// estimate, 0.5 px noise and 20 random distractor points per frame. Every frame is ok and within
// the chi2(6) 99.99% bound of the Cramér–Rao covariance (fixed seeds: deterministic).
TEST(MvrpEstimator, ChainedTrajectoryWithNoiseAndDistractors) {
  const auto beacons = PaperBeacons();
  const auto est = PaperEstimator();
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(0, 511), v(0, 383);
  Pose previous = Offset(PreContact(), 1, -1, 1, 1, -1, 1);  // GPS/INS prior
  int wrong_pairs = 0;
  for (int k = 0; k < 71; ++k) {
    const Pose truth{0, 80 - 0.5 * k, 60 - 0.5 * k, 0, 0, 0};
    auto extracted = testing::AddNoise(testing::ProjectBeacons(truth, beacons), 0.5, &rng);
    for (int d = 0; d < 20; ++d) extracted.emplace_back(u(rng), v(rng));
    const FrameEstimate f = est.Estimate(extracted, previous);
    ASSERT_EQ(f.status, FrameStatus::kOk) << "frame " << k;
    for (const Match& m : f.pairs) wrong_pairs += m.beacon != m.point;
    std::vector<Eigen::Vector3d> used;
    for (const Match& m : f.pairs) used.push_back(beacons[m.beacon]);
    Eigen::Matrix<double, 6, 6> cov;
    ASSERT_TRUE(PoseCovariance(PaperCamera(), kPaperPitchDeg, used, truth, 0.5, &cov));
    const Eigen::Matrix<double, 6, 1> e = f.pose.Vector() - truth.Vector();
    EXPECT_LT(e.dot(cov.ldlt().solve(e)), 27.9) << "frame " << k;
    previous = f.pose;
  }
  EXPECT_EQ(wrong_pairs, 0);
}

TEST(MvrpOptions, DefaultsAreValidAndCheckCatchesInvalid) {
  EXPECT_EQ(MvrpOptions{}.Check(), "");
  auto bad = [](auto mutate) {
    MvrpOptions o;
    mutate(o);
    return o.Check();
  };
  EXPECT_NE(bad([](MvrpOptions& o) { o.t1_px = -1; }), "");
  EXPECT_NE(bad([](MvrpOptions& o) { o.t2_percent = std::nan(""); }), "");
  EXPECT_NE(bad([](MvrpOptions& o) { o.max_iterations = 0; }), "");
  EXPECT_NE(bad([](MvrpOptions& o) { o.tolerance = 0; }), "");
  EXPECT_NE(bad([](MvrpOptions& o) { o.lm_max_iterations = -3; }), "");
  EXPECT_NE(bad([](MvrpOptions& o) { o.diverged_rms_px = 0; }), "");
  EXPECT_NE(bad([](MvrpOptions& o) { o.diverged_step_m = -1; }), "");
  EXPECT_NE(bad([](MvrpOptions& o) { o.diverged_step_deg = INFINITY; }), "");
  EXPECT_NE(bad([](MvrpOptions& o) { o.max_iterations = 0; }).find("max_iterations"),
            std::string::npos);
}

TEST(MvrpOptions, SetByKeyAcceptsValidRejectsUnknownAndBad) {
  MvrpOptions o;
  EXPECT_EQ(SetMvrpOption(&o, "t1_px", 3.5), "");
  EXPECT_EQ(o.t1_px, 3.5);
  EXPECT_EQ(SetMvrpOption(&o, "max_iterations", 7), "");
  EXPECT_EQ(o.max_iterations, 7);
  EXPECT_EQ(SetMvrpOption(&o, "t2_percent", 0), "");  // T2 = 0 is allowed
  EXPECT_EQ(o.t2_percent, 0);

  const MvrpOptions before = o;
  const std::string unknown = SetMvrpOption(&o, "t3_px", 1);
  EXPECT_EQ(unknown.rfind("expected", 0), 0u) << unknown;
  EXPECT_NE(unknown.find("got 't3_px'"), std::string::npos) << unknown;
  for (const auto& [key, value] :
       std::vector<std::pair<std::string, double>>{{"max_iterations", 2.5},
                                                   {"max_iterations", 0},
                                                   {"lm_max_iterations", -1},
                                                   {"tolerance", 0},
                                                   {"t1_px", -0.1},
                                                   {"t2_percent", std::nan("")},
                                                   {"diverged_rms_px", INFINITY},
                                                   {"diverged_step_m", 0},
                                                   {"diverged_step_deg", -5}}) {
    const std::string e = SetMvrpOption(&o, key, value);
    EXPECT_EQ(e.rfind("expected", 0), 0u) << key << "=" << value << ": " << e;
    EXPECT_NE(e.find(", got "), std::string::npos) << e;
  }
  EXPECT_EQ(MvrpOptionValues(o), MvrpOptionValues(before));  // unchanged on error
}

TEST(MvrpOptions, ValuesListEveryKeyAndRoundTrip) {
  MvrpOptions o;
  o.t1_px = 4;
  o.lm_max_iterations = 12;
  o.diverged_step_deg = 15;
  o.gross_error_worst_only = 1;
  o.min_pairs = 4;
  o.integrity = false;
  o.monitor.alert_limit_m = 0.75;
  const auto values = MvrpOptionValues(o);
  EXPECT_EQ(values.size(), 18u);
  MvrpOptions copy;
  for (const auto& [key, value] : values) EXPECT_EQ(SetMvrpOption(&copy, key, value), "") << key;
  EXPECT_EQ(MvrpOptionValues(copy), values);
  EXPECT_EQ(values.at("lm_max_iterations"), 12);
  EXPECT_EQ(values.at("tolerance"), 1e-6);
  EXPECT_EQ(values.at("gross_error_worst_only"), 1);
  EXPECT_NE(SetMvrpOption(&copy, "gross_error_worst_only", 2), "");
  EXPECT_NE(SetMvrpOption(&copy, "min_pairs", 2), "") << "LM needs at least 3";
  EXPECT_EQ(values.at("min_pairs"), 4);
  EXPECT_EQ(values.at("integrity"), 0);
  EXPECT_EQ(values.at("alert_limit_m"), 0.75);
  EXPECT_EQ(values.count("sigma_px"), 0u) << "the detector's, not a scene key";
  EXPECT_NE(SetMvrpOption(&copy, "integrity", 0.5), "");
  EXPECT_NE(SetMvrpOption(&copy, "integrity_risk", 0), "");
  EXPECT_NE(SetMvrpOption(&copy, "false_alarm", 1), "");
  EXPECT_NE(SetMvrpOption(&copy, "alert_limit_deg", 0), "");
  EXPECT_EQ(SetMvrpOption(&copy, "exclusion", 0), "");
  EXPECT_FALSE(copy.monitor.exclusion);
}

// min_pairs = 4: an exactly determined 3-pair fit (which cannot be checked) is lost, not ok.
TEST(MvrpEstimator, MinPairsFourRefusesExactlyDeterminedFits) {
  const Pose truth = PreContact();
  const auto uv = testing::ProjectBeacons(truth, PaperBeacons());
  const std::vector<Eigen::Vector2d> three = {uv[0], uv[3], uv[6]},
                                     four = {uv[0], uv[3], uv[5], uv[6]};
  const Pose start = Offset(truth, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1);
  EXPECT_EQ(PaperEstimator().Estimate(three, start).status, FrameStatus::kOk)
      << "the paper's N_M >= 3";
  MvrpOptions o = PaperRule();
  o.min_pairs = 4;
  const FrameEstimate f = PaperEstimator(o).Estimate(three, start);
  EXPECT_EQ(f.status, FrameStatus::kLost);
  EXPECT_EQ(f.pose.Vector(), start.Vector()) << "carried forward";
  EXPECT_EQ(PaperEstimator(o).Estimate(four, start).status, FrameStatus::kOk);
}

// After frames whose estimate was not trusted, the initial value is that many frames old: the
// step bounds scale with it, so a correct solution is not flagged for the truth having moved on.
TEST(MvrpEstimator, StepBoundsScaleWithFramesSinceTheInitialValueWasTrusted) {
  MvrpOptions o = PaperRule();
  o.diverged_step_m = 1.0;
  const MvrpEstimator est = PaperEstimator(o);
  const Pose truth = PreContact();
  const auto uv = testing::ProjectBeacons(truth, PaperBeacons());
  const Pose stale = Offset(truth, 0, 1.5, 1.5, 0, 0, 0);  // 2.1 m behind: three frames' motion
  EXPECT_EQ(est.Estimate(uv, stale, 1).status, FrameStatus::kDiverged);
  const FrameEstimate f = est.Estimate(uv, stale, 3);
  EXPECT_EQ(f.status, FrameStatus::kOk);
  EXPECT_LT(MaxError(f.pose, truth), 1e-6);
}

}  // namespace
}  // namespace mvrp
