// The viewer's overlays (sim/overlay.h) on a flat image: each mark where its point is, in its
// colour.
#include "sim/report/overlay.h"

#include <gtest/gtest.h>

namespace mvrp {
namespace {

bool Is(const cv::Mat& img, int u, int v, const cv::Scalar& c) {
  const cv::Vec3b p = img.at<cv::Vec3b>(v, u);
  return p[0] == c[0] && p[1] == c[1] && p[2] == c[2];
}

TEST(Overlay, MarksWhereThePointsAre) {
  cv::Mat img(150, 200, CV_8UC3, cv::Scalar(90, 60, 30));
  std::vector<BeaconTruth> beacons(3);
  beacons[0].uv = {60, 80};
  beacons[0].in_view = beacons[0].visible = true;
  beacons[1].uv = {140, 100};
  beacons[1].in_view = beacons[1].visible = true;
  beacons[2].uv = {30, 120};  // occluded: no ring
  beacons[2].in_view = true;
  ChainFrame f;
  f.extracted = {{70, 80}, {150, 120}, {100, 60}};
  f.mvrp.pairs = {{0, 0, 10.0}};
  f.mvrp.rejected = {{1, 1, 22.4}};
  const OverlayStyle s;
  DrawOverlays(beacons, f, {"frame 0/1", "error"}, s, &img);

  EXPECT_TRUE(Is(img, 60 + s.ring_radius_px, 80, s.truth));  // ring
  EXPECT_TRUE(Is(img, 140, 100 - s.ring_radius_px, s.truth));
  EXPECT_FALSE(Is(img, 30 + s.ring_radius_px, 120, s.truth));
  EXPECT_TRUE(Is(img, 60, 80, s.matched));    // the pair's line starts at the truth ...
  EXPECT_TRUE(Is(img, 64, 80, s.matched));    // ... and runs to its point
  EXPECT_TRUE(Is(img, 70, 80, s.extracted));  // dots on top
  EXPECT_TRUE(Is(img, 100, 60, s.extracted));
  EXPECT_TRUE(Is(img, 150, 120, s.rejected));  // cross centre on the rejected point
  EXPECT_TRUE(Is(img, 150 + s.cross_half_px, 120 + s.cross_half_px, s.rejected));
  EXPECT_TRUE(Is(img, 2, 2, s.bar));
  EXPECT_TRUE(Is(img, 10, 140, cv::Scalar(90, 60, 30)));  // elsewhere untouched
}

TEST(Overlay, TextNamesFrameDetectorStatusAndError) {
  Pose truth;
  truth.y = 80;
  ChainFrame f;
  f.mvrp.pose = truth;
  f.mvrp.pose.x = 0.25;
  f.mvrp.pose.psi = 359.5;  // wrapped to -0.5
  f.mvrp.status = FrameStatus::kOk;
  OverlayCaption c;
  c.frame = 3;
  c.last_frame = 70;
  c.detector = "fast";
  const auto t = OverlayText(c, truth, {}, f);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_NE(t[0].find("frame 3/70  fast  ok"), std::string::npos) << t[0];
  EXPECT_NE(t[1].find("x +0.250"), std::string::npos) << t[1];
  EXPECT_NE(t[1].find("psi -0.50"), std::string::npos) << t[1];
  EXPECT_EQ(t[1].find("-0.000"), std::string::npos) << t[1];
  EXPECT_NE(t[1].find("PL -"), std::string::npos) << "no covariance: " << t[1];
  f.mvrp.status = FrameStatus::kUnavailable;
  f.mvrp.integrity.has_covariance = true;
  f.mvrp.integrity.pl_pos_m = 2.5;
  f.mvrp.integrity.pl_att_deg = 1.25;
  const auto u = OverlayText(c, truth, {}, f);
  EXPECT_NE(u[0].find("fast  unavailable"), std::string::npos) << u[0];
  EXPECT_NE(u[1].find("PL 2.50 m 1.25 deg"), std::string::npos) << u[1];
}

}  // namespace
}  // namespace mvrp
