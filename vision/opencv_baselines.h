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
    v("threshold", threshold), v("nonmax", nonmax), v("border", border);
    v("max_points", max_points);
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
    v("block_size", block_size), v("ksize", ksize), v("k", k), v("threshold_rel", threshold_rel);
    v("threshold_abs", threshold_abs), v("nms_radius", nms_radius), v("border", border);
    v("max_points", max_points);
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
    v("quality", quality), v("min_distance", min_distance), v("block_size", block_size);
    v("gradient_size", gradient_size), v("min_response", min_response), v("border", border);
    v("max_points", max_points);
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
