// Per-point uncertainty (vision/point_uncertainty.h, vision/beacon_fit.h): the image noise
// estimate against known noise, the +fit centre covariance against a Monte Carlo of the same light
// with noise, the light measure and the error model's override.
#include "vision/point_uncertainty.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "synthetic.h"
#include "vision/beacon_fit.h"
#include "vision/detector.h"

namespace mvrp {
namespace {

// A smooth shaded background (a ramp and a slow sine, the kind of sky and hull shading the mask
// ignores), a bright edge and a few lights, plus i.i.d. Gaussian noise of sigma DN.
cv::Mat Scene(double sigma, unsigned seed) {
  cv::Mat v(240, 320, CV_8UC1);
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0, sigma);
  for (int y = 0; y < v.rows; ++y)
    for (int x = 0; x < v.cols; ++x) {
      const double base = 60 + 0.2 * x + 25 * std::sin(y / 40.0) + (x > 200 ? 50 : 0);
      v.at<uchar>(y, x) = testing::Clamp8(base + n(rng));
    }
  for (int i = 0; i < 6; ++i) testing::AddLight(&v, 30.3 + 45 * i, 120.6, 2.5, 0.7, 300);
  return v;
}

TEST(ImageNoise, MeasuresKnownNoiseWithinTenPercent) {
  for (double sigma : {1.5, 4.0, 8.0, 12.0}) {
    const double est = ImageNoiseDn(Scene(sigma, 7));
    EXPECT_NEAR(est / sigma, 1.0, 0.1) << "sigma " << sigma << " read as " << est;
  }
}

TEST(ImageNoise, ANoiselessImageReadsAsItsQuantisation) {
  const double est = ImageNoiseDn(Scene(0.0, 7));
  EXPECT_LE(est, 0.6);
  EXPECT_GE(est, 1 / std::sqrt(12.0) - 1e-9);
}

// The fit's covariance of the centre against the scatter of the centre over 400 noisy renderings
// of the same light: the reported standard deviations within 20 % of the measured ones (about
// the mean: the model's own error, a bias of about 0.01 px here where the synthetic light is not
// exactly the fit's profile, is what the error model's fit_floor_px is for; it stays under it).
TEST(FitCovariance, AgreesWithAMonteCarloOfTheSameLight) {
  for (double sigma : {2.0, 6.0}) {
    const cv::Point2d centre(30.35, 24.7);
    cv::Mat clean(50, 60, CV_8UC1, cv::Scalar(70));
    testing::AddLight(&clean, centre.x, centre.y, 1.8, 0.7, 220);
    std::mt19937 rng(11);
    std::normal_distribution<double> n(0, sigma);
    double mu = 0, mv = 0, su = 0, sv = 0, cu = 0, cv_ = 0;
    int k = 0;
    for (int trial = 0; trial < 400; ++trial) {
      cv::Mat v = clean.clone();
      for (int y = 0; y < v.rows; ++y)
        for (int x = 0; x < v.cols; ++x)
          v.at<uchar>(y, x) = testing::Clamp8(clean.at<uchar>(y, x) + n(rng));
      const BeaconFitResult fit =
          FitBeacon(v, cv::Point2f(30, 25), BeaconFitOptions(), ImageNoiseDn(v));
      if (fit.status != BeaconFitStatus::kRefined) continue;
      const double du = fit.centre.x - centre.x, dv = fit.centre.y - centre.y;
      mu += du, mv += dv, su += du * du, sv += dv * dv;
      cu += fit.cov[0], cv_ += fit.cov[2];
      ++k;
    }
    ASSERT_GT(k, 380) << "sigma " << sigma;
    mu /= k, mv /= k;
    const double sd_u = std::sqrt(su / k - mu * mu), sd_v = std::sqrt(sv / k - mv * mv);
    EXPECT_NEAR(std::sqrt(cu / k) / sd_u, 1.0, 0.2) << "u, sigma " << sigma;
    EXPECT_NEAR(std::sqrt(cv_ / k) / sd_v, 1.0, 0.2) << "v, sigma " << sigma;
    EXPECT_LT(std::hypot(mu, mv), 0.02) << "sigma " << sigma;
  }
}

TEST(LightMeasure, SizeAndContrastOfADisc) {
  cv::Mat v(40, 40, CV_8UC1, cv::Scalar(50));
  testing::AddLight(&v, 20, 20, 2.5, 0.0, 150);
  const LightMeasure m = MeasureLight(v, cv::Point2f(20, 20));
  EXPECT_NEAR(m.background, 50, 1);
  EXPECT_NEAR(m.contrast, 150, 2);
  EXPECT_NEAR(m.radius_px, 2.5, 0.3);  // pixels at or above half the contrast: the disc
  EXPECT_EQ(m.saturated, 0);
}

// The model gives every point a covariance; sigma_px overrides it with sigma_px² I.
TEST(ErrorModel, ModelOrOverride) {
  cv::Mat v = Scene(4.0, 3);
  std::string err;
  auto fit = CreateDetector("harris+fit", {}, &err, nullptr);
  ASSERT_TRUE(fit) << err;
  std::vector<FeaturePoint> pts;
  fit->Extract(v, ImageNoiseDn(v), &pts);
  ASSERT_FALSE(pts.empty());
  int refined = 0;
  for (const auto& p : pts) {
    EXPECT_GT(p.cov_uu, 0);
    EXPECT_GT(p.cov_vv, 0);
    refined += p.fit_uu > 0;
  }
  EXPECT_GE(refined, 6) << "the six lights are refined";
  auto fixed = CreateDetector("harris+fit", {{"sigma_px", 0.3}}, &err, nullptr);
  ASSERT_TRUE(fixed) << err;
  fixed->Extract(v, ImageNoiseDn(v), &pts);
  for (const auto& p : pts) {
    EXPECT_FLOAT_EQ(p.cov_uu, 0.09f);
    EXPECT_FLOAT_EQ(p.cov_vv, 0.09f);
    EXPECT_EQ(p.cov_uv, 0.0f);
  }
  std::string bad_key;
  EXPECT_FALSE(CreateDetector("harris", {{"model_floor_px", -1}}, &err, &bad_key));
  EXPECT_EQ(bad_key, "model_floor_px");
}

}  // namespace
}  // namespace mvrp
