// SUSAN (vision/susan.h): n(r0) on hand-made configurations, the detector (with its vectorised
// early rejections) against a brute-force evaluation of the definition, and the false-corner tests.
#include "vision/susan.h"

#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "tests/vision/synthetic.h"

namespace mvrp {
namespace {

TEST(SusanTest, MaskHas37PixelsInRowsOf3577753) {
  const auto& mask = SusanMask();
  int widths[7] = {0};
  for (const cv::Point& p : mask) widths[p.y + 3]++;
  const int expected[7] = {3, 5, 7, 7, 7, 5, 3};
  for (int i = 0; i < 7; ++i) EXPECT_EQ(widths[i], expected[i]) << i;
  EXPECT_EQ(std::count(mask.begin(), mask.end(), cv::Point(0, 0)), 1);
}

TEST(SusanTest, UsanAreaOnHandMadeConfigurations) {
  const double t = 25;
  // Uniform: every pixel assimilates the nucleus, n = 37 (nucleus included).
  const cv::Mat uniform(9, 9, CV_8UC1, cv::Scalar(100));
  EXPECT_NEAR(SusanUsanArea(uniform, 4, 4, t), 37, 1e-9);
  // Half-plane: nucleus on the first bright column, so the columns dx >= 0 assimilate:
  // 7 + 7 + 5 + 3 = 22 >= g (no corner on a straight edge); on the last dark column likewise.
  cv::Mat half(9, 9, CV_8UC1, cv::Scalar(40));
  half.colRange(4, 9).setTo(200);
  EXPECT_NEAR(SusanUsanArea(half, 4, 4, t), 22, 1e-9);
  EXPECT_NEAR(SusanUsanArea(half, 3, 4, t), 22, 1e-9);
  // A 90° corner, nucleus at the corner pixel of the bright quadrant: 4 + 4 + 3 + 2 = 13 < g.
  cv::Mat corner(9, 9, CV_8UC1, cv::Scalar(40));
  corner(cv::Rect(4, 4, 5, 5)).setTo(200);
  EXPECT_NEAR(SusanUsanArea(corner, 4, 4, t), 13, 1e-9);
  // Outside that corner (dark, diagonal neighbour): all but the 6 bright mask pixels
  // (1,1), (1,2), (1,3), (2,1), (2,2), (3,1).
  EXPECT_NEAR(SusanUsanArea(corner, 3, 3, t), 37 - 6, 1e-9);
  // A single bright pixel: its USAN is itself.
  cv::Mat spot(9, 9, CV_8UC1, cv::Scalar(40));
  spot.at<uchar>(4, 4) = 250;
  EXPECT_NEAR(SusanUsanArea(spot, 4, 4, t), 1, 1e-9);
  // c = exp(−(Δ/t)⁶): a difference of exactly t counts e⁻¹.
  cv::Mat step(9, 9, CV_8UC1, cv::Scalar(100));
  step.at<uchar>(1, 4) = 125;
  EXPECT_NEAR(SusanUsanArea(step, 4, 4, t), 36 + std::exp(-1.0), 1e-9);
}

// Brute force: R from SusanUsanArea at every pixel, then the same 5×5 suppression rule.
std::vector<FeaturePoint> BruteForce(const cv::Mat& v, const SusanOptions& o) {
  cv::Mat r = cv::Mat::zeros(v.size(), CV_64FC1);
  for (int y = o.border; y < v.rows - o.border; ++y)
    for (int x = o.border; x < v.cols - o.border; ++x) {
      const double n = SusanUsanArea(v, x, y, o.t);
      if (n < o.g && o.g - n > o.min_response) r.at<double>(y, x) = o.g - n;
    }
  std::vector<FeaturePoint> out;
  for (int y = 0; y < v.rows; ++y)
    for (int x = 0; x < v.cols; ++x) {
      const double c = r.at<double>(y, x);
      if (c <= 0) continue;
      bool keep = true;
      for (int dy = -o.nms_radius; dy <= o.nms_radius && keep; ++dy)
        for (int dx = -o.nms_radius; dx <= o.nms_radius && keep; ++dx) {
          const int xx = x + dx, yy = y + dy;
          if ((dx == 0 && dy == 0) || xx < 0 || yy < 0 || xx >= v.cols || yy >= v.rows) continue;
          const double q = r.at<double>(yy, xx);
          keep = (dy < 0 || (dy == 0 && dx < 0)) ? c > q : c >= q;
        }
      if (keep) out.push_back({cv::Point2f(x, y), static_cast<float>(c)});
    }
  return out;
}

TEST(SusanTest, DetectorEqualsBruteForceDefinition) {
  std::mt19937 rng(5);
  int total = 0;
  for (double t : {25.0, 60.0}) {
    for (int trial = 0; trial < 3; ++trial) {
      // Smooth shading, blocks, spots and noise.
      cv::Mat v(50, 71, CV_8UC1);
      std::uniform_int_distribution<int> level(0, 255), noise(-3, 3);
      cv::Mat blocks(6, 8, CV_8UC1);
      for (int i = 0; i < blocks.rows * blocks.cols; ++i)
        blocks.data[i] = static_cast<uchar>(level(rng));
      cv::resize(blocks, v, v.size(), 0, 0, cv::INTER_NEAREST);
      for (int i = 0; i < 6; ++i)
        testing::AddBlob(&v, 5 + level(rng) % 60, 5 + level(rng) % 40, 0.8 + 0.2 * i, 255);
      for (int y = 0; y < v.rows; ++y)
        for (int x = 0; x < v.cols; ++x)
          v.at<uchar>(y, x) = cv::saturate_cast<uchar>(v.at<uchar>(y, x) + x / 10 + noise(rng));
      SusanOptions o;
      o.t = t;
      o.max_points = 100000;
      SusanDetector d(o);
      std::vector<FeaturePoint> got;
      d.Detect(v, &got);
      std::vector<FeaturePoint> want = BruteForce(v, o);
      std::sort(got.begin(), got.end(), [](const FeaturePoint& a, const FeaturePoint& b) {
        return a.pt.y != b.pt.y ? a.pt.y < b.pt.y : a.pt.x < b.pt.x;
      });
      ASSERT_EQ(got.size(), want.size()) << "t " << t << " trial " << trial;
      for (size_t i = 0; i < got.size(); ++i) {
        EXPECT_EQ(got[i].pt, want[i].pt);
        EXPECT_NEAR(got[i].response, want[i].response, 1e-4);
      }
      total += static_cast<int>(got.size());
    }
  }
  EXPECT_GT(total, 30);
}

// A straight edge: n ≈ 22 ≥ g everywhere (the sharp step), so no corner.
TEST(SusanTest, SharpEdgeUsanIsAboutHalfTheMask) {
  const cv::Mat edge = testing::Edge(40, 40, 20.5);
  for (int x = 16; x <= 24; ++x) EXPECT_GE(SusanUsanArea(edge, x, 20, 60), 18.5) << x;
}

// An anti-aliased edge of high contrast (> 2t): its middle pixels match neither side, their USAN
// is the edge line itself and plain SUSAN fires along it. Smith's false-corner tests remove those
// (most of them: the USAN centroid lies near the nucleus) while keeping a square corner.
TEST(SusanTest, BlurredEdgeFalseCornersRemovedByTheOptionalTests) {
  const cv::Mat blurred = testing::Edge(80, 60, 40.3, 20, 20, 240);  // tilted, anti-aliased
  SusanOptions plain;
  plain.t = 25;
  SusanOptions tested = plain;
  tested.false_corner_tests = true;
  std::vector<FeaturePoint> pts, pts_tested;
  SusanDetector(plain).Detect(blurred, &pts);
  EXPECT_GE(pts.size(), 8u);
  SusanDetector(tested).Detect(blurred, &pts_tested);
  EXPECT_LE(pts_tested.size(), pts.size() / 2) << pts.size();
  SusanDetector(tested).Detect(testing::Rectangle(80, 60, 20.5, 15.5, 60.5, 45.5), &pts);
  EXPECT_EQ(pts.size(), 4u);
}

TEST(SusanTest, OptionsCheck) {
  SusanOptions o;
  EXPECT_EQ(o.Check(), "");
  o.g = 40;
  EXPECT_EQ(o.Check(), "g: expected > 1 and <= 37, got 40");
}

}  // namespace
}  // namespace mvrp
