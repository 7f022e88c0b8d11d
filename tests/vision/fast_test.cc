// FAST (vision/fast.h): the vectorised segment test with early rejection against a brute-force
// implementation of the definition, against OpenCV's FAST-9, and FAST-12 on edges and corners.
#include "vision/fast.h"

#include <random>

#include <gtest/gtest.h>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "tests/vision/synthetic.h"

namespace mvrp {
namespace {

// The definition, directly: some run of `arc` contiguous circle pixels all brighter than
// I(P) + ε or all darker than I(P) − ε.
bool BruteForceCorner(const cv::Mat& v, int x, int y, int eps, int arc) {
  const int p = v.at<uchar>(y, x);
  for (int sign : {1, -1}) {
    for (int start = 0; start < 16; ++start) {
      bool all = true;
      for (int i = 0; i < arc && all; ++i) {
        const cv::Point d = FastCircle()[(start + i) % 16];
        all = sign * (v.at<uchar>(y + d.y, x + d.x) - p) > eps;
      }
      if (all) return true;
    }
  }
  return false;
}

int BruteForceScore(const cv::Mat& v, int x, int y, int arc) {
  int eps = -1;
  while (eps < 255 && BruteForceCorner(v, x, y, eps + 1, arc)) ++eps;
  return eps;
}

cv::Mat RandomImage(int cols, int rows, unsigned seed, int levels) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> u(0, levels - 1);
  cv::Mat small(rows / 4 + 1, cols / 4 + 1, CV_8UC1), v;
  for (int y = 0; y < small.rows; ++y)
    for (int x = 0; x < small.cols; ++x)
      small.at<uchar>(y, x) = static_cast<uchar>(u(rng) * 255 / (levels - 1));
  // Blocky structure (corners, edges, spots) plus per-pixel noise.
  cv::resize(small, v, cv::Size(cols, rows), 0, 0, cv::INTER_NEAREST);
  std::normal_distribution<double> noise(0, 6);
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x)
      v.at<uchar>(y, x) = cv::saturate_cast<uchar>(v.at<uchar>(y, x) + noise(rng));
  return v;
}

TEST(FastTest, CircleIsTheRadius3BresenhamCircle) {
  const auto& c = FastCircle();
  for (int i = 0; i < 16; ++i) {
    const double r = std::hypot(c[i].x, c[i].y);
    EXPECT_GE(r, 2.8);
    EXPECT_LE(r, 3.2);
    const cv::Point d = c[(i + 1) % 16] - c[i];
    EXPECT_LE(std::max(std::abs(d.x), std::abs(d.y)), 1);  // contiguous
  }
  EXPECT_EQ(c[0], cv::Point(0, -3));
  EXPECT_EQ(c[4], cv::Point(3, 0));
  EXPECT_EQ(c[8], cv::Point(0, 3));
  EXPECT_EQ(c[12], cv::Point(-3, 0));
}

TEST(FastTest, SegmentTestEqualsBruteForceOnRandomImages) {
  FastBuffers buffers;
  int total = 0;
  for (unsigned seed = 1; seed <= 6; ++seed) {
    // Odd width: the vectorised loop's scalar tail runs too.
    const cv::Mat v = RandomImage(77 + static_cast<int>(seed), 53, seed, seed % 2 ? 3 : 8);
    for (int arc : {9, 12, 14}) {
      for (int eps : {5, 20, 60}) {
        std::vector<cv::Point> corners;
        std::vector<float> scores;
        FastSegmentTest(v, eps, arc, 3, &corners, &scores, &buffers);
        ASSERT_EQ(corners.size(), scores.size());
        std::vector<cv::Point> expected;
        for (int y = 3; y < v.rows - 3; ++y)
          for (int x = 3; x < v.cols - 3; ++x)
            if (BruteForceCorner(v, x, y, eps, arc)) expected.emplace_back(x, y);
        ASSERT_EQ(corners, expected) << "seed " << seed << " arc " << arc << " eps " << eps;
        for (size_t i = 0; i < corners.size(); ++i)
          EXPECT_EQ(scores[i], BruteForceScore(v, corners[i].x, corners[i].y, arc));
        total += static_cast<int>(corners.size());
      }
    }
  }
  EXPECT_GT(total, 500);  // the comparison saw plenty of corners
}

// With arc = 9 our segment test is OpenCV's FAST-9 (same strict inequalities) before suppression.
TEST(FastTest, Arc9EqualsOpenCvFast9WithoutSuppression) {
  FastBuffers buffers;
  for (unsigned seed = 11; seed <= 13; ++seed) {
    const cv::Mat v = RandomImage(96, 64, seed, 4);
    for (int eps : {10, 30}) {
      std::vector<cv::Point> corners;
      FastSegmentTest(v, eps, 9, 3, &corners, nullptr, &buffers);
      std::vector<cv::KeyPoint> kps;
      cv::FAST(v, kps, eps, false, cv::FastFeatureDetector::TYPE_9_16);
      std::vector<cv::Point> cv_corners;
      for (const cv::KeyPoint& k : kps) cv_corners.emplace_back(cvRound(k.pt.x), cvRound(k.pt.y));
      std::sort(cv_corners.begin(), cv_corners.end(),
                [](cv::Point a, cv::Point b) { return a.y != b.y ? a.y < b.y : a.x < b.x; });
      EXPECT_EQ(corners, cv_corners) << "seed " << seed << " eps " << eps;
    }
  }
}

TEST(FastTest, StraightEdgeHasAtMostNineContiguousSoNoFast12Corner) {
  FastBuffers buffers;
  for (double angle : {0.0, 30.0, 45.0, 70.0}) {
    const cv::Mat edge = testing::Edge(64, 64, 32.3, angle);
    std::vector<cv::Point> corners;
    FastSegmentTest(edge, 10, 12, 3, &corners, nullptr, &buffers);
    EXPECT_TRUE(corners.empty()) << angle;
    // The longest run of brighter or darker circle pixels over the whole image.
    int longest = 0;
    for (int y = 3; y < edge.rows - 3; ++y)
      for (int x = 3; x < edge.cols - 3; ++x)
        for (int arc = longest + 1; arc <= 16 && BruteForceCorner(edge, x, y, 10, arc); ++arc)
          longest = arc;
    EXPECT_GE(longest, 7) << angle;
    EXPECT_LE(longest, 9) << angle;
  }
}

TEST(FastTest, SharpCornerIsFoundSquareCornerIsNot) {
  // A 60° wedge: its apex region has <= 4 of 16 ring pixels inside.
  const cv::Point2d apex(20.3, 30.2);
  const double half = 30 * CV_PI / 180;
  const cv::Mat wedge =
      testing::Triangle(80, 60, apex, apex + 50 * cv::Point2d(std::cos(half), -std::sin(half)),
                        apex + 50 * cv::Point2d(std::cos(half), std::sin(half)));
  FastDetector fast{FastOptions()};
  std::vector<FeaturePoint> pts;
  fast.Detect(wedge, &pts);
  double best = 1e9;
  for (const FeaturePoint& p : pts) best = std::min(best, cv::norm(cv::Point2d(p.pt) - apex));
  EXPECT_LT(best, 2.5);
  fast.Detect(testing::Rectangle(80, 60, 20.3, 15.7, 60.2, 45.4), &pts);
  EXPECT_TRUE(pts.empty());
}

TEST(FastTest, ScoreIsTheLargestThresholdStillPassing) {
  const cv::Mat disc = testing::Disc(40, 40, 20, 20, 1.2, 50, 200);
  FastBuffers buffers;
  std::vector<cv::Point> corners;
  std::vector<float> scores;
  FastSegmentTest(disc, 10, 12, 3, &corners, &scores, &buffers);
  ASSERT_FALSE(corners.empty());
  for (size_t i = 0; i < corners.size(); ++i) {
    const int s = static_cast<int>(scores[i]);
    EXPECT_TRUE(BruteForceCorner(disc, corners[i].x, corners[i].y, s, 12));
    EXPECT_FALSE(BruteForceCorner(disc, corners[i].x, corners[i].y, s + 1, 12));
  }
}

}  // namespace
}  // namespace mvrp
