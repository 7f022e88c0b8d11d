// Sub-pixel refinement (vision/subpixel.h) and non-maximum suppression (vision/nms.h).
#include "vision/subpixel.h"

#include <gtest/gtest.h>

#include "tests/vision/synthetic.h"
#include "vision/nms.h"

namespace mvrp {
namespace {

TEST(SubpixelTest, CentroidFindsDiscCentresWithinATenthOfAPixel) {
  SubpixelOptions o;
  for (double radius : {1.0, 2.0, 3.0}) {
    for (double fx : {0.0, 0.25, 0.5, 0.8}) {
      const cv::Point2f centre(30 + static_cast<float>(fx), 25.6f);
      const cv::Mat disc = testing::Disc(60, 50, centre.x, centre.y, radius, 90, 255);
      // Start from the nearest pixel and from one a pixel off.
      for (cv::Point2f start : {cv::Point2f(std::round(centre.x), std::round(centre.y)),
                                cv::Point2f(std::round(centre.x) + 1, std::round(centre.y) - 1)}) {
        std::vector<FeaturePoint> pts = {{start, 1}};
        RefineSubpixel(disc, o, &pts);
        EXPECT_LT(cv::norm(pts[0].pt - centre), 0.1) << radius << " " << fx;
        EXPECT_EQ(pts[0].response, 1);
      }
    }
  }
}

TEST(SubpixelTest, CornersAndDarkPointsAreLeftAlone) {
  SubpixelOptions o;
  const cv::Mat rect = testing::Rectangle(60, 50, 20.5, 15.5, 50.5, 45.5);
  std::vector<FeaturePoint> pts = {{cv::Point2f(21, 16), 1}};
  RefineSubpixel(rect, o, &pts);
  EXPECT_EQ(pts[0].pt, cv::Point2f(21, 16));  // the bright region runs out of the window
  const cv::Mat dark(40, 40, CV_8UC1, cv::Scalar(100));
  pts = {{cv::Point2f(20, 20), 1}};
  RefineSubpixel(dark, o, &pts);
  EXPECT_EQ(pts[0].pt, cv::Point2f(20, 20));  // no weight at all
}

TEST(SubpixelTest, PointsNearTheImageEdgeStayFinite) {
  const cv::Mat disc = testing::Disc(30, 30, 1.2, 28.4, 1.5);
  std::vector<FeaturePoint> pts = {{cv::Point2f(1, 28), 1}};
  RefineSubpixel(disc, SubpixelOptions(), &pts);
  EXPECT_TRUE(std::isfinite(pts[0].pt.x) && std::isfinite(pts[0].pt.y));
  EXPECT_LT(cv::norm(pts[0].pt - cv::Point2f(1, 28)), 3.0);
}

TEST(NmsTest, KeepsOnePixelOfAPlateauAndLocalMaxima) {
  cv::Mat r = cv::Mat::zeros(10, 10, CV_32FC1);
  r.at<float>(2, 2) = 5;
  r.at<float>(2, 3) = 5;  // plateau with (2, 2): the first in raster order wins
  r.at<float>(3, 2) = 4;
  r.at<float>(7, 7) = 1;  // weak but alone
  r.at<float>(7, 8) = 0.5f;
  std::vector<cv::Point> candidates = {{2, 2}, {3, 2}, {2, 3}, {7, 7}, {8, 7}};
  std::vector<FeaturePoint> out;
  SuppressNonMaxima(r, candidates, 1, &out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].pt, cv::Point2f(2, 2));
  EXPECT_EQ(out[1].pt, cv::Point2f(7, 7));
  KeepStrongest(1, &out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].response, 5);
}

}  // namespace
}  // namespace mvrp
