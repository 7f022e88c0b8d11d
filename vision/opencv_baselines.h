// OpenCV baselines in the same registry as the paper's detectors (not in the paper):
//   fast9-cv       cv::FAST with TYPE_9_16 and its own non-maximum suppression (score: OpenCV's);
//   harris-cv      cv::cornerHarris (box window of block_size, 3×3 Sobel) + the same relative
//                  threshold and non-maximum suppression as `harris`;
//   shi-tomasi-cv  cv::goodFeaturesToTrack (min eigenvalue, quality level, min distance).
// Each drops points within `border` px of the image edge and keeps the max_points strongest.
//
// Defaults and why: as for the paper's detectors (vision/harris.h, vision/fast.h): thresholds
// relative to the frame's strongest response where the response scales with contrast, ε = 20 for
// FAST. block_size = 7 (harris-cv) so that the box window reaches the gradient ring of a beacon of
// radius 3 px; 5 for shi-tomasi-cv, whose minimum eigenvalue peaks at the centre anyway. OpenCV's
// FAST non-maximum suppression needs a strictly larger score than all 8 neighbours, so a plateau
// of equal scores (a pixel-aligned square corner, some small discs) gives no point at all.
#pragma once

#include "util/options.h"

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "vision/detector.h"

namespace mvrp {

struct Fast9CvOptions {
  int threshold = 20;    // ε, grey levels
  bool nonmax = true;    // OpenCV's 3×3 non-maximum suppression
  int border = 4;        // px (cv::FAST itself skips 3)
  int max_points = 200;  // keep the strongest

  std::string Check() const;
  template <class V>
  void Visit(V&& v) {
    v("threshold", threshold, Closed(0, 254), "epsilon, grey levels");
    v("nonmax", nonmax, AnyValue(), "OpenCV's 3x3 non-maximum suppression");
    v("border", border, Closed(3, 1000), "px (cv::FAST itself skips 3)");
    v("max_points", max_points, Closed(1, 1000000), "keep the strongest");
  }
};

struct HarrisCvOptions {
  int block_size = 7;           // side of cv::cornerHarris's box window
  int ksize = 3;                // Sobel aperture
  double k = 0.04;              // k_H
  double threshold_rel = 0.01;  // R > threshold_rel · max R ...
  double threshold_abs = 1e-6;  // ... and R > threshold_abs (OpenCV's units)
  int nms_radius = 1;
  int border = 4;
  int max_points = 200;

  std::string Check() const;
  template <class V>
  void Visit(V&& v) {
    v("block_size", block_size, Closed(2, 31), "side of cv::cornerHarris's box window");
    v("ksize", ksize, OddIn(1, 7), "Sobel aperture");
    v("k", k, Closed(0.04, 0.06), "k_H");
    v("threshold_rel", threshold_rel, Closed(0, 1), "R > threshold_rel x max R");
    v("threshold_abs", threshold_abs, Closed(0, 1e30), "and R > threshold_abs (OpenCV's units)");
    v("nms_radius", nms_radius, Closed(1, 10), "non-maximum suppression in a (2r+1)^2 window");
    v("border", border, Closed(1, 1000), "points closer to the image edge are dropped, px");
    v("max_points", max_points, Closed(1, 1000000), "keep the strongest");
  }
};

struct ShiTomasiCvOptions {
  double quality = 0.01;       // min eigenvalue > quality · (largest min eigenvalue)
  double min_distance = 3;     // px between kept points
  int block_size = 5;          // window side
  int gradient_size = 3;       // Sobel aperture
  double min_response = 1e-3;  // floor on the min eigenvalue (OpenCV's units: about a
                               // corner of 10 grey levels; stops a lone edge's noise)
  int border = 4;
  int max_points = 200;

  std::string Check() const;
  template <class V>
  void Visit(V&& v) {
    v("quality", quality, OpenLow(0, 1), "min eigenvalue > quality x (largest min eigenvalue)");
    v("min_distance", min_distance, Closed(0, 1000), "px between kept points");
    v("block_size", block_size, Closed(2, 31), "window side");
    v("gradient_size", gradient_size, OddIn(1, 7), "Sobel aperture");
    v("min_response", min_response, Closed(0, 1e30),
      "floor on the min eigenvalue (OpenCV's units)");
    v("border", border, Closed(1, 1000), "points closer to the image edge are dropped, px");
    v("max_points", max_points, Closed(1, 1000000), "keep the strongest");
  }
};

class Fast9CvDetector : public Detector {
 public:
  explicit Fast9CvDetector(const Fast9CvOptions& options, std::string name = "fast9-cv");
  const std::string& name() const override { return name_; }
  void Detect(const cv::Mat& v, std::vector<FeaturePoint>* out) override;
  DetectorParams Params() const override;

 private:
  Fast9CvOptions options_;
  std::string name_;
  std::vector<cv::KeyPoint> keypoints_;
};

class HarrisCvDetector : public Detector {
 public:
  explicit HarrisCvDetector(const HarrisCvOptions& options, std::string name = "harris-cv");
  const std::string& name() const override { return name_; }
  void Detect(const cv::Mat& v, std::vector<FeaturePoint>* out) override;
  DetectorParams Params() const override;

 private:
  HarrisCvOptions options_;
  std::string name_;
  cv::Mat response_;
  std::vector<cv::Point> candidates_;
};

class ShiTomasiCvDetector : public Detector {
 public:
  explicit ShiTomasiCvDetector(const ShiTomasiCvOptions& options,
                               std::string name = "shi-tomasi-cv");
  const std::string& name() const override { return name_; }
  void Detect(const cv::Mat& v, std::vector<FeaturePoint>* out) override;
  DetectorParams Params() const override;

 private:
  ShiTomasiCvOptions options_;
  std::string name_;
  cv::Mat mask_;
  std::vector<cv::Point2f> corners_;
  std::vector<float> quality_;
};

}  // namespace mvrp
