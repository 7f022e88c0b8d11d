// SUSAN corner detector (§3.2; Smith and Brady 1997) with the 37-pixel circular mask.
//
//   c(r, r0) = exp(−((I(r) − I(r0)) / t)⁶),   n(r0) = Σ_r c(r, r0)   (37 pixels, nucleus included,
//   so max n = 37),   R(r0) = g − n(r0) where n(r0) < g, else 0,   g = ½·max n = 18.5,
//
// then non-maximum suppression in a 5×5 window (nms_radius = 2). c comes from a 511-entry look-up
// table indexed by I(r) − I(r0) + 255.
//
// Smith's false-corner tests (SusanFalseCornerTests) are an option, off by default: the paper does
// not use them, and they reject the centre of a symmetric blob, i.e. a beacon (on the 71 paper
// frames they keep 2113 of 3715 points, miss 1.2 beacons a frame and leave 85% of frames ok). They
// are the tests of his program (SUSAN 2l, susan_corners), as he defines them. Over the 37-pixel
// mask, with n = Σ c and the first moment m = Σ c·(dx, dy):
//   centroid: the USAN's centre of gravity m/n lies more than 1/√2 px from the nucleus,
//     2·|m|² > n² (strictly);
//   contiguity: the pixels towards it belong to the USAN. The walk steps k = 1, 2, 3 px along the
//     dominant axis of m (x where |m_y| < |m_x|, else y), in the direction of its sign, and
//     round(k·f) px along the other axis, f = minor / |major| (halves away from zero); it may
//     leave the mask (offsets like (3, 2) and (3, 3) lie in its 7×7 box only). The three
//     similarities must sum to more than 2.9.
// His program evaluates the same expressions in integers on his table ⌊100·c⌋ (thresholds n²/2
// and 290), up to 0.01 below c (0.99 from a few grey levels to ≈ 0.45t); here they use the float
// table, so points near a threshold differ (paper frames, t = 60, his setup: 1847 of his 1951
// points are among the option's 1899). Elsewhere his program differs from the paper's detector:
// t = 20 by default, 7×7 suppression, a 5-px border (t, nms_radius = 3, border = 5 give those).
// tests/vision/susan_test.cc checks the option against a transcription of his program.
//
// Speed: n < g needs many dissimilar pixels, and two vectorised tests reject the rest exactly.
// (1) With D the largest difference with c(D) ≥ (g − 1)/36, a nucleus whose 7×7 neighbourhood lies
// within [I(r0) − D, I(r0) + D] has n ≥ 1 + 36·c(D) ≥ g (7×7 max and min: cv::dilate, cv::erode).
// (2) With q0 = ⌊g − 1⌋ + 1 and D' the largest difference with c(D') ≥ (g − 1)/q0, q0 or more mask
// pixels within D' of the nucleus prove n ≥ g (counted 16 nuclei at a time). Only the remaining
// pixels (near edges and spots) get the exact table sum (fixed point, 2⁻²⁰ resolution), which stops
// as soon as the partial sum reaches g; the result is the definition's.
//
// Defaults and why: t = 60 (Smith used 20–25 on natural images). In the rendered frames a beacon
// (V ≈ 255) sits on the hull (V ≈ 90–170), a contrast ≥ 85 > t, so the blob stays dissimilar from
// its surroundings and SUSAN fires at it: at the peak of a small blob the USAN is the blob's top
// (n ≈ 1–13 < g); on a larger, flat-topped (saturated) beacon the smallest USANs are its rim
// pixels, whose intermediate values match nothing, so the point lands on the rim, 1.5–3 px from the
// centre (this is the definition's behaviour, and the paper's SUSAN is the least accurate, Table
// 3). The renderer's anti-aliased silhouettes (hull ≈ 90 against sky ≈ 190) have one middle pixel ≈
// 50 from both sides: t above half the edge contrast makes it similar to both, so silhouettes are
// not "corners" (with t = 25 they fill max_points and crowd the beacons out). On a sharp straight
// step n ≈ 22 ≥ g: no corner. A beacon seen against the bright sky (contrast < t) is not found.
#pragma once

#include "util/options.h"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "vision/detector.h"

namespace mvrp {

struct SusanOptions {
  double t = 60;                    // brightness difference threshold t, grey levels
  double g = 18.5;                  // geometric threshold, ½ max n for the 37-pixel mask
  bool false_corner_tests = false;  // Smith's centroid and contiguity tests (see above)
  double min_response = 0;          // R > min_response (R ≤ g)
  int nms_radius = 2;               // 5×5 (§3.2)
  int border = 4;                   // px from the image edge; at least the mask radius 3
  int max_points = 200;             // keep the strongest

  std::string Check() const;
  template <class V>
  void Visit(V&& v) {
    v("t", t, OpenLow(0, 255), "brightness difference threshold t, grey levels");
    v("g", g, OpenLow(1, 37), "geometric threshold, half the max n of the 37-pixel mask");
    v("false_corner_tests", false_corner_tests, AnyValue(),
      "Smith's centroid and contiguity tests");
    v("min_response", min_response, Closed(0, 37), "R > min_response (R <= g)");
    v("nms_radius", nms_radius, Closed(1, 10), "non-maximum suppression radius (2: 5x5, §3.2)");
    v("border", border, Closed(3, 1000), "px from the image edge; at least the mask radius 3");
    v("max_points", max_points, Closed(1, 1000000), "keep the strongest");
  }
};

// The 37 offsets (dx, dy) of the circular mask, rows of 3, 5, 7, 7, 7, 5, 3; the nucleus is (0, 0).
const std::array<cv::Point, 37>& SusanMask();

// n(r0) at pixel (x, y), at least 3 px from the image edge, computed directly from the definition
// (std::exp, no table, no early rejection): for tests.
double SusanUsanArea(const cv::Mat& v, int x, int y, double t);

// Smith's false-corner tests (above) for a nucleus with n < g. c: the similarity c(r, r0) of each
// pixel of the 7×7 neighbourhood, row-major, c[(dy + 3)·7 + dx + 3]; the nucleus is c[24] (1).
// True when both tests pass.
bool SusanFalseCornerTests(const std::array<float, 49>& c);

class SusanDetector : public Detector {
 public:
  explicit SusanDetector(const SusanOptions& options, std::string name = "susan");
  const std::string& name() const override { return name_; }
  void Detect(const cv::Mat& v, std::vector<FeaturePoint>* out) override;
  DetectorParams Params() const override;

 private:
  bool PassesFalseCornerTests(const uchar* nucleus) const;

  SusanOptions options_;
  std::string name_;
  std::array<float, 511> lut_;          // c for I(r) − I(r0) + 255
  std::array<int32_t, 511> lut_fixed_;  // the same, times 2^20, rounded
  int similar_max_diff_ = -1;           // D (−1: no rejection possible)
  int count_max_diff_ = -1;             // D' (−1: no rejection by count)
  int reject_count_ = 37;               // q0
  std::array<int, 36> offsets_;         // byte offsets of the non-nucleus mask pixels (for step_)
  size_t step_ = 0;
  cv::Mat kernel7_;      // 7×7 ones, the structuring element
  cv::Mat max7_, min7_;  // CV_8UC1, max and min over each pixel's 7×7 neighbourhood
  cv::Mat response_;     // CV_32FC1, zero except at the current candidates
  std::vector<cv::Point> candidates_;
};

}  // namespace mvrp
