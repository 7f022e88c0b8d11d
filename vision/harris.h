// Harris corner detector (§3.1; Harris and Stephens 1988), written here rather than calling
// cv::cornerHarris (that is the `harris-cv` baseline).
//
//   M_H(u,v) = Σ w(u,v) [I_U²  I_U·I_V; I_U·I_V  I_V²],   R = det(M_H) − k·Tr(M_H)²,
//
// I_U, I_V: 3×3 Sobel derivatives scaled by 1/8, i.e. grey levels per pixel; w: a Gaussian window
// of standard deviation sigma (separable, truncated at 2.5σ); image borders reflected (OpenCV's
// BORDER_REFLECT_101). A corner is a local maximum of R in a (2·nms_radius+1)² window with
// R > max(threshold_abs, threshold_rel · max R).
//
// Defaults and why: the beacons are bright, roughly Gaussian blobs (σ ≈ 0.8–2 px). On a blob the
// gradients lie on a ring of radius ≈ σ_blob around the centre, pointing in every direction, so M_H
// is isotropic and R peaks at the centre provided the window reaches the ring: sigma = 2 does for
// blobs up to σ ≈ 2 and flat discs up to radius 3 (σ = 1 splits those into a ring of maxima).
// R scales with contrast⁴, so a fixed threshold cannot suit both a beacon on the grey hull and one
// on the brighter sky; the threshold is relative (1% of the frame's strongest response, as OpenCV's
// quality level) with a small absolute floor (threshold_abs = 1: R of a corner of a few grey
// levels) so a flat or nearly flat image gives nothing. Along a straight edge M_H has rank one and
// R = −k·Tr² < 0: no corners. k = 0.04, the lower end of the paper's 0.04–0.06.
#pragma once

#include "util/options.h"

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "vision/detector.h"

namespace mvrp {

struct HarrisOptions {
  double k = 0.04;              // k_H, 0.04 to 0.06 (§3.1)
  double sigma = 2.0;           // σ of the Gaussian window w(u,v), px
  double threshold_rel = 0.01;  // R > threshold_rel · (max R of the image) ...
  double threshold_abs = 1.0;   // ... and R > threshold_abs (grey levels⁴ per px⁴)
  int nms_radius = 1;           // non-maximum suppression in a (2r+1)² window
  int border = 4;               // points closer than this to the image edge are dropped, px
  int max_points = 200;         // keep the strongest

  std::string Check() const;
  template <class V>
  void Visit(V&& v) {
    v("k", k, Closed(0.04, 0.06), "k_H of R = det M - k_H (tr M)^2 (§3.1)");
    v("sigma", sigma, OpenLow(0, 10), "sigma of the Gaussian window w(u,v), px");
    v("threshold_rel", threshold_rel, Closed(0, 1), "R > threshold_rel x (the image's max R)");
    v("threshold_abs", threshold_abs, Closed(0, 1e30),
      "and R > threshold_abs (grey levels^4/px^4)");
    v("nms_radius", nms_radius, Closed(1, 10), "non-maximum suppression in a (2r+1)^2 window");
    v("border", border, Closed(1, 1000), "points closer to the image edge are dropped, px");
    v("max_points", max_points, Closed(1, 1000000), "keep the strongest");
  }
};

// Side length of the Gaussian window for sigma: 2·ceil(2.5σ)+1 (the tails beyond hold ~1%).
int HarrisWindowSize(double sigma);

// Scratch images reused across calls.
struct HarrisBuffers {
  cv::Mat padded;         // CV_8UC1, the image with a 1-pixel reflected border
  cv::Mat uu, uv, vv;     // CV_32FC1: I_U², I_U·I_V, I_V²
  cv::Mat suu, suv, svv;  // CV_32FC1: their Gaussian-weighted sums, the entries of M_H
};

// R(u,v) for every pixel into *response (CV_32FC1); returns max R (0 for an empty image).
float HarrisResponse(const cv::Mat& v, double sigma, double k, cv::Mat* response,
                     HarrisBuffers* buffers);

class HarrisDetector : public Detector {
 public:
  explicit HarrisDetector(const HarrisOptions& options, std::string name = "harris");
  const std::string& name() const override { return name_; }
  void Detect(const cv::Mat& v, std::vector<FeaturePoint>* out) override;
  DetectorParams Params() const override;

 private:
  HarrisOptions options_;
  std::string name_;
  HarrisBuffers buffers_;
  cv::Mat response_;
  std::vector<cv::Point> candidates_;
};

}  // namespace mvrp
