// FAST corner detector (§3.3; Rosten and Drummond 2006), FAST-12 by default.
//
// The 16 pixels x of the radius-3 Bresenham circle around P; P is a corner when at least t_F
// (option `arc`, default 12 = ¾ of 16) contiguous circle pixels are all brighter than I(P) + ε or
// all darker than I(P) − ε (ε: option `threshold`). OpenCV's cv::FAST offers arcs of 9, 7 and 5
// only, hence this implementation. Early rejection: an arc of t_F contiguous pixels contains at
// least ⌊t_F/4⌋ of the four compass pixels (3 for FAST-12), so P is tested fully only when that
// many compass pixels are brighter, or that many darker; the compass test is vectorised along each
// row. Corner score: the largest ε for which P is still a corner. Non-maximum suppression of the
// score in a 3×3 window (nms_radius = 1).
//
// Defaults and why: at the centre of a beacon (a bright blob of radius 1.5–4 px) the radius-3 ring
// is darker all round, by about 0.7·(peak − background) or more (≥ 35 grey levels even on the
// bright sky). ε = 10 also keeps more of the larger, saturated beacons, whose ring reaches their
// bright rim (over the paper's 71 frames ε = 20 missed 22 of 497 beacon images by > 2 px, ε = 10
// 14: a ring pixel within ε of the saturated peak breaks the arc, by definition), while the hull's
// smooth shading (a few grey levels over 3 px) never passes. A straight edge gives at most 9
// contiguous pixels (no FAST-12 corner); a square 90° corner gives 11, so FAST-12, by its
// definition, fires only on corners sharper than about 90° and on blobs.
#pragma once

#include "util/options.h"

#include <array>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "vision/detector.h"

namespace mvrp {

struct FastOptions {
  int threshold = 10;    // ε, grey levels
  int arc = 12;          // t_F, contiguous pixels of 16 (9 to 16)
  int nms_radius = 1;    // 3×3
  int border = 4;        // px from the image edge; at least the circle radius 3
  int max_points = 200;  // keep the strongest

  std::string Check() const;
  template <class V>
  void Visit(V&& v) {
    v("threshold", threshold, Closed(0, 254), "epsilon, grey levels");
    v("arc", arc, Closed(9, 16), "t_F, contiguous pixels of the 16-pixel circle");
    v("nms_radius", nms_radius, Closed(1, 10), "non-maximum suppression radius (1: 3x3)");
    v("border", border, Closed(3, 1000), "px from the image edge; at least the circle radius 3");
    v("max_points", max_points, Closed(1, 1000000), "keep the strongest");
  }
};

// The 16 circle offsets (dx, dy), clockwise from (0, −3); the compass pixels are 0, 4, 8 and 12.
const std::array<cv::Point, 16>& FastCircle();

// Reusable scratch for FastSegmentTest.
struct FastBuffers {
  std::vector<uchar> flags;
};

// The segment test before non-maximum suppression, on every pixel at least `border` (>= 3) from
// the image edge: appends the corners in raster order to *corners and, when scores is not null,
// their scores (the largest ε for which each is still a corner) to *scores.
void FastSegmentTest(const cv::Mat& v, int threshold, int arc, int border,
                     std::vector<cv::Point>* corners, std::vector<float>* scores,
                     FastBuffers* buffers);

class FastDetector : public Detector {
 public:
  explicit FastDetector(const FastOptions& options, std::string name = "fast");
  const std::string& name() const override { return name_; }
  void Detect(const cv::Mat& v, std::vector<FeaturePoint>* out) override;
  DetectorParams Params() const override;

 private:
  FastOptions options_;
  std::string name_;
  FastBuffers buffers_;
  cv::Mat response_;  // CV_32FC1, zero except at the current candidates
  std::vector<cv::Point> candidates_;
  std::vector<float> scores_;
};

}  // namespace mvrp
