// The renderer's CPU impairment stages on synthetic linear images: blooming conserves charge and
// spills only above full well, vignetting follows cos^4, glare falls off with the angle from the
// sun and vanishes behind the hull, the auto-exposure loop lags toward its target, JPEG is
// deterministic and loses more at lower quality, haze follows Koschmieder's law.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "render/auto_exposure.h"
#include "render/haze.h"
#include "render/jpeg.h"
#include "render/optics.h"

namespace mvrp {
namespace {

cv::Mat Flat(float level, int w = 64, int h = 48) {
  return cv::Mat(h, w, CV_32FC3, cv::Scalar(level, level, level));
}

TEST(Bloom, ConservesChargeAndSpillsOnlyAboveFullWell) {
  cv::Mat img = Flat(0.2f), scratch;
  img.at<cv::Vec3f>(24, 32) = cv::Vec3f(6, 6, 6);  // 6x full well at gain 1
  const cv::Mat before = img.clone();
  BloomOptions o;
  o.spill = 0.8;
  o.sigma_px = 1.0;
  o.streak_px = 3.0;
  Bloom(o, 1.0, &img, &scratch);
  EXPECT_NEAR(cv::sum(img)[0], cv::sum(before)[0], 1e-3);  // charge conserved
  // The excess left the pixel and reached its neighbours, more along the column than across.
  EXPECT_NEAR(img.at<cv::Vec3f>(24, 32)[0], 6 - 0.8 * 5 + 0, 0.5);
  const float below = img.at<cv::Vec3f>(27, 32)[0] - 0.2f,
              right = img.at<cv::Vec3f>(24, 35)[0] - 0.2f;
  EXPECT_GT(below, 0.01f);
  EXPECT_GT(below, 5 * right);
  // Nothing above full well: the image is unchanged.
  cv::Mat dim = Flat(0.9f), dim_before = dim.clone();
  Bloom(o, 1.0, &dim, &scratch);
  EXPECT_EQ(cv::norm(dim, dim_before, cv::NORM_INF), 0.0);
  // A higher gain lowers the radiance at which the pixel saturates: 0.9 spills at gain 2 only.
  cv::Mat spot = Flat(0.2f), spot_before;
  spot.at<cv::Vec3f>(24, 32) = cv::Vec3f(0.9f, 0.9f, 0.9f);
  spot_before = spot.clone();
  Bloom(o, 1.0, &spot, &scratch);
  EXPECT_EQ(cv::norm(spot, spot_before, cv::NORM_INF), 0.0);
  Bloom(o, 2.0, &spot, &scratch);
  EXPECT_LT(spot.at<cv::Vec3f>(24, 32)[0], 0.9f);
  EXPECT_GT(spot.at<cv::Vec3f>(25, 32)[0], 0.2f);
}

TEST(Vignetting, FollowsCosineFourthOfTheFieldAngle) {
  const PinholeView k{50, 50, 31.5, 23.5};
  cv::Mat img = Flat(1.0f), map;
  ApplyVignetting({1.0}, k, &map, &img);
  const double x = (0 - 31.5) / 50, y = (0 - 23.5) / 50;
  const double c2 = 1 / (1 + x * x + y * y);
  EXPECT_NEAR(img.at<cv::Vec3f>(0, 0)[1], c2 * c2, 1e-6);
  EXPECT_GT(img.at<cv::Vec3f>(23, 31)[1], 0.999f);
  cv::Mat half = Flat(1.0f), map2;
  ApplyVignetting({0.5}, k, &map2, &half);
  EXPECT_NEAR(half.at<cv::Vec3f>(0, 0)[1], 0.5 + 0.5 * c2 * c2, 1e-6);
}

TEST(Glare, VeilFallsOffFromTheSunAndIsHiddenBehindTheHull) {
  const PinholeView k{50, 50, 31, 23};
  GlareOptions o;
  o.veil = 1.0;
  o.halo_deg = 3;
  o.sun_radiance = 50;
  o.flare = 0.3;
  const Eigen::Vector3d sun(0, 0, 1);  // on the optical axis: pixel (31, 23)
  cv::Mat sky_depth = cv::Mat::zeros(48, 64, CV_32FC1);
  cv::Mat img = Flat(0.0f);
  AddGlare(o, k, sun, sky_depth, &img);
  const float near = img.at<cv::Vec3f>(23, 40)[0], far = img.at<cv::Vec3f>(23, 63)[0];
  EXPECT_GT(near, far);
  EXPECT_GT(far, 0.f);
  EXPECT_GT(img.at<cv::Vec3f>(23, 31)[0], 10.f);  // the sun's disc
  // The same sun behind the hull (depth at its pixel): no glare at all.
  cv::Mat hull_depth = cv::Mat::ones(48, 64, CV_32FC1) * 60.f;
  cv::Mat hidden = Flat(0.0f);
  AddGlare(o, k, sun, hull_depth, &hidden);
  EXPECT_EQ(cv::norm(hidden, cv::NORM_INF), 0.0);
}

TEST(AutoExposure, LagsTowardTheTargetAndClamps) {
  AutoExposureOptions o;
  o.target = 0.3;
  o.time_constant_s = 0.5;
  const double dt = 0.04, metered = 0.1;  // scene at 0.1: wanted gain 3
  double g = 1.0;
  g = NextExposureGain(o, 1.0, g, metered, dt);
  const double a = 1 - std::exp(-dt / 0.5);
  EXPECT_NEAR(std::log(g), a * std::log(3.0), 1e-12);
  for (int i = 0; i < 200; ++i) g = NextExposureGain(o, 1.0, g, metered, dt);
  EXPECT_NEAR(g, 3.0, 1e-3);
  o.time_constant_s = 0;  // no lag
  EXPECT_NEAR(NextExposureGain(o, 1.0, 1.0, metered, dt), 3.0, 1e-12);
  o.max_gain = 2;
  EXPECT_EQ(NextExposureGain(o, 1.0, 1.0, metered, dt), 2.0);
  EXPECT_NEAR(MeteredLevel(Flat(0.25f)), 0.25, 1e-7);
}

TEST(Jpeg, DeterministicAndLossierAtLowerQuality) {
  cv::Mat rgb(48, 64, CV_8UC3);
  cv::randu(rgb, 0, 255);
  cv::GaussianBlur(rgb, rgb, cv::Size(5, 5), 1.5);
  std::vector<uchar> buf;
  cv::Mat a = rgb.clone(), b = rgb.clone(), low = rgb.clone();
  JpegRoundTrip(90, &a, &buf);
  JpegRoundTrip(90, &b, &buf);
  JpegRoundTrip(10, &low, &buf);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, rgb, cv::NORM_L1), 0.0);
  EXPECT_GT(cv::norm(low, rgb, cv::NORM_L1), 2 * cv::norm(a, rgb, cv::NORM_L1));
}

TEST(Haze, ContrastFallsToFivePercentAtTheVisibility) {
  HazeOptions o;
  EXPECT_EQ(HazeExtinction(o), 0.0);
  o.visibility_m = 2000;
  EXPECT_NEAR(HazeTransmittance(o, 2000), 0.05, 1e-12);
  EXPECT_NEAR(HazeTransmittance(o, 0), 1.0, 1e-12);
}

}  // namespace
}  // namespace mvrp
