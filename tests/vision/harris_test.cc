// Harris (vision/harris.h): the response map against a direct per-pixel evaluation of
// R = det(M_H) − k·Tr(M_H)², and the sign of R on edges and corners.
#include "vision/harris.h"

#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "tests/vision/synthetic.h"

namespace mvrp {
namespace {

// R at (x, y), straight from the definition: 3×3 Sobel / 8 at every pixel of the window, the
// window's Gaussian weights, the 2×2 matrix. Pixels at least window/2 + 1 from the edge.
double DirectR(const cv::Mat& v, int x, int y, double sigma, double k) {
  const int ksize = HarrisWindowSize(sigma), h = ksize / 2;
  const cv::Mat g = cv::getGaussianKernel(ksize, sigma, CV_64F);
  auto I = [&](int xx, int yy) { return static_cast<double>(v.at<uchar>(yy, xx)); };
  double a = 0, b = 0, c = 0;
  for (int dy = -h; dy <= h; ++dy)
    for (int dx = -h; dx <= h; ++dx) {
      const int u = x + dx, w = y + dy;
      const double gx = ((I(u + 1, w - 1) + 2 * I(u + 1, w) + I(u + 1, w + 1)) -
                         (I(u - 1, w - 1) + 2 * I(u - 1, w) + I(u - 1, w + 1))) /
                        8;
      const double gy = ((I(u - 1, w + 1) + 2 * I(u, w + 1) + I(u + 1, w + 1)) -
                         (I(u - 1, w - 1) + 2 * I(u, w - 1) + I(u + 1, w - 1))) /
                        8;
      const double weight = g.at<double>(dy + h) * g.at<double>(dx + h);
      a += weight * gx * gx;
      b += weight * gx * gy;
      c += weight * gy * gy;
    }
  return a * c - b * b - k * (a + c) * (a + c);
}

TEST(HarrisTest, ResponseEqualsDirectComputation) {
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> u(-8, 8);
  // A corner, two edges and noise: R of both signs.
  cv::Mat v = testing::Rectangle(37, 30, 12.3, 10.6, 60, 60);
  for (int y = 0; y < v.rows; ++y)
    for (int x = 0; x < v.cols; ++x)
      v.at<uchar>(y, x) = cv::saturate_cast<uchar>(v.at<uchar>(y, x) + u(rng));
  for (double sigma : {1.0, 2.0}) {
    for (double k : {0.04, 0.06}) {
      cv::Mat response;
      HarrisBuffers buffers;
      const float max_r = HarrisResponse(v, sigma, k, &response, &buffers);
      const int m = HarrisWindowSize(sigma) / 2 + 1;
      double direct_max = 0;
      int positive = 0, negative = 0;
      for (int y = m; y < v.rows - m; ++y)
        for (int x = m; x < v.cols - m; ++x) {
          const double r = DirectR(v, x, y, sigma, k);
          direct_max = std::max(direct_max, r);
          (r > 0 ? positive : negative)++;
          EXPECT_NEAR(response.at<float>(y, x), r, 1e-3 * std::abs(r) + 1e-2) << x << "," << y;
        }
      EXPECT_GE(max_r, direct_max * (1 - 1e-4));
      EXPECT_GT(positive, 0);
      EXPECT_GT(negative, 0);
    }
  }
}

TEST(HarrisTest, NegativeAlongAnEdgePositiveAtACorner) {
  HarrisBuffers buffers;
  cv::Mat response;
  const cv::Mat edge = testing::Edge(60, 60, 30.5);
  HarrisResponse(edge, 2.0, 0.04, &response, &buffers);
  double max_r = 0, min_r = 0;
  cv::minMaxLoc(response(cv::Rect(8, 8, 44, 44)), &min_r, &max_r);
  EXPECT_LE(max_r, 1e-3);  // rank-one M_H: R = −k·Tr² (and 0 far from the edge)
  EXPECT_LT(min_r, -100);
  const cv::Mat rect = testing::Rectangle(60, 60, 20.5, 20.5, 50.5, 50.5);
  HarrisResponse(rect, 2.0, 0.04, &response, &buffers);
  EXPECT_GT(response.at<float>(22, 22), 1000);
}

TEST(HarrisTest, OptionsCheck) {
  HarrisOptions o;
  EXPECT_EQ(o.Check(), "");
  o.k = 0.07;
  EXPECT_EQ(o.Check(), "k: expected 0.04 to 0.06, got 0.07");
  o = HarrisOptions();
  o.sigma = 0;
  EXPECT_NE(o.Check().find("sigma: expected"), std::string::npos);
}

}  // namespace
}  // namespace mvrp
