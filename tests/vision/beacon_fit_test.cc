// The model fit of a beacon light (vision/beacon_fit.h) on synthetic lights with known centres:
// blurred, saturated discs on a flat background and beside a brightness step, against the centroid
// of vision/subpixel.h; and its rejection of what is not a light.
#include "vision/beacon_fit.h"

#include <gtest/gtest.h>

#include <random>

#include "tests/vision/synthetic.h"
#include "vision/subpixel.h"

namespace mvrp {
namespace {

cv::Point2f Round(cv::Point2d p) { return cv::Point2f(std::round(p.x), std::round(p.y)); }

// Lights as the paper frames show them: radius 1.2 to 2.8 px, PSF σ 0.6 px, 380 DN added to the
// hull's 90 (a saturated core), and a dimmer one that does not saturate. The synthetic light is
// integrated over each pixel's area, the model is sampled at pixel centres: that mismatch costs up
// to 0.045 px (measured) on the smallest discs, hence 0.05 px.
TEST(BeaconFitTest, FindsSaturatedAndUnsaturatedLightsWithinATwentiethOfAPixel) {
  for (double radius : {1.2, 2.0, 2.8})
    for (double amplitude : {120.0, 380.0})
      for (double fx : {0.0, 0.3, 0.5, 0.8}) {
        const cv::Point2d centre(30 + fx, 25.4 - fx / 2);
        cv::Mat v(50, 60, CV_8UC1, cv::Scalar(90));
        testing::AddLight(&v, centre.x, centre.y, radius, 0.6, amplitude);
        for (cv::Point2f start : {Round(centre), Round(centre) + cv::Point2f(1, -1)}) {
          const BeaconFitResult fit = FitBeacon(v, start, BeaconFitOptions());
          ASSERT_EQ(fit.status, BeaconFitStatus::kRefined) << radius << " " << amplitude;
          EXPECT_LT(cv::norm(fit.centre - centre), 0.05) << radius << " " << amplitude << " " << fx;
          EXPECT_FALSE(fit.step);
        }
      }
}

// A light 1 to 3 px from a hull brightness step (90 → 195 DN; straight and tilted), its core
// saturated: the centroid is pulled toward the bright side or left at the detection, the fit is
// not.
TEST(BeaconFitTest, LightBesideABrightnessStepIsFoundWhereTheCentroidIsNot) {
  for (double angle : {0.0, 30.0})
    for (double distance : {1.0, 2.0, 3.0})
      for (double radius : {1.5, 2.5}) {
        const double a = angle * CV_PI / 180;
        const double edge_x =
            30.5;  // the edge passes through (edge_x, rows / 2), normal (cos, sin)
        const cv::Point2d centre = cv::Point2d(edge_x, 25) -
                                   distance * cv::Point2d(std::cos(a), std::sin(a)) +
                                   cv::Point2d(0.3, -0.35);
        cv::Mat v = testing::Edge(60, 50, edge_x, angle, 90, 195);
        testing::AddLight(&v, centre.x, centre.y, radius, 0.6, 380);
        const cv::Point2f start = Round(centre);
        const BeaconFitResult fit = FitBeacon(v, start, BeaconFitOptions());
        ASSERT_EQ(fit.status, BeaconFitStatus::kRefined) << angle << " " << distance;
        EXPECT_TRUE(fit.step);
        const double fit_error = cv::norm(fit.centre - centre);
        EXPECT_LT(fit_error, 0.05) << angle << " " << distance << " " << radius;
        std::vector<FeaturePoint> centroid = {{start, 1}};
        RefineSubpixel(v, SubpixelOptions(), &centroid);
        EXPECT_GT(cv::norm(cv::Point2d(centroid[0].pt) - centre), std::max(0.05, 3 * fit_error))
            << angle << " " << distance << " " << radius;
      }
}

// Read noise (σ = 2 DN) costs little: the fit still finds the centre within 0.05 px.
TEST(BeaconFitTest, ToleratesReadNoise) {
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 2);
  const cv::Point2d centre(30.35, 24.7);
  cv::Mat v = testing::Edge(60, 50, 32.5, 10, 90, 195);
  testing::AddLight(&v, centre.x, centre.y, 2.0, 0.6, 380);
  for (int y = 0; y < v.rows; ++y)
    for (int x = 0; x < v.cols; ++x)
      v.at<uchar>(y, x) = testing::Clamp8(v.at<uchar>(y, x) + noise(rng));
  const BeaconFitResult fit = FitBeacon(v, Round(centre), BeaconFitOptions());
  ASSERT_EQ(fit.status, BeaconFitStatus::kRefined);
  EXPECT_LT(cv::norm(fit.centre - centre), 0.05);
}

// A plain corner, a straight edge, a corner of a saturated region and a flat image have no peak
// above their surroundings: rejected before any fit, the detection kept as it is.
TEST(BeaconFitTest, RejectsWhatIsNotALight) {
  const BeaconFitOptions o;
  const cv::Mat corner = testing::Rectangle(60, 50, 20.5, 15.5, 50.5, 45.5, 90, 195);
  const cv::Mat saturated = testing::Rectangle(60, 50, 20.5, 15.5, 50.5, 45.5, 90, 255);
  const cv::Mat edge = testing::Edge(60, 50, 30.5, 20, 90, 195);
  const cv::Mat flat(50, 60, CV_8UC1, cv::Scalar(128));
  for (const cv::Mat* v : {&corner, &saturated, &edge, &flat}) {
    const cv::Point2f start(21, 16);
    const BeaconFitResult fit = FitBeacon(*v, start, o);
    EXPECT_EQ(fit.status, BeaconFitStatus::kNoPeak);
    EXPECT_EQ(cv::Point2f(fit.centre), start);
  }
}

TEST(BeaconFitTest, PoorFitsAndWindowsOutsideTheImageAreRejected) {
  cv::Mat v(50, 60, CV_8UC1, cv::Scalar(90));
  testing::AddLight(&v, 30.3, 25.6, 2.0, 0.6, 380);
  testing::AddLight(&v, 3.2, 25.0, 1.5, 0.6, 380);
  BeaconFitOptions strict;
  strict.max_rms = 1e-3;  // no model of a quantised image fits this well
  EXPECT_EQ(FitBeacon(v, cv::Point2f(30, 26), strict).status, BeaconFitStatus::kPoorFit);
  const BeaconFitResult edge = FitBeacon(v, cv::Point2f(3, 25), BeaconFitOptions());
  EXPECT_EQ(edge.status, BeaconFitStatus::kOutsideImage);
  EXPECT_EQ(cv::Point2f(edge.centre), cv::Point2f(3, 25));
}

TEST(BeaconFitTest, RejectedPointsAreKeptOrDropped) {
  cv::Mat v = testing::Rectangle(80, 60, 40.5, 10.5, 75.5, 50.5, 90, 195);
  testing::AddLight(&v, 20.4, 30.7, 2.0, 0.6, 380);
  const std::vector<FeaturePoint> detected = {{{20, 31}, 3}, {{41, 11}, 2}};
  BeaconFitOptions o;
  std::vector<FeaturePoint> pts = detected;
  RefineBeaconFit(v, o, &pts);
  ASSERT_EQ(pts.size(), 2u);
  EXPECT_LT(cv::norm(pts[0].pt - cv::Point2f(20.4f, 30.7f)), 0.05);
  EXPECT_EQ(pts[0].response, 3);
  EXPECT_EQ(pts[1].pt, detected[1].pt);
  o.drop_rejected = true;
  pts = detected;
  RefineBeaconFit(v, o, &pts);
  ASSERT_EQ(pts.size(), 1u);
  EXPECT_EQ(pts[0].response, 3);
}

TEST(BeaconFitTest, OptionsAreChecked) {
  EXPECT_EQ(BeaconFitOptions().Check(), "");
  BeaconFitOptions o;
  o.radius = 2;
  EXPECT_EQ(o.Check().rfind("radius:", 0), 0u) << o.Check();
  o = BeaconFitOptions();
  o.robust_scale = 0;
  EXPECT_EQ(o.Check().rfind("robust_scale:", 0), 0u) << o.Check();
  o = BeaconFitOptions();
  o.max_rms = -1;
  EXPECT_EQ(o.Check().rfind("max_rms:", 0), 0u) << o.Check();
}

}  // namespace
}  // namespace mvrp
