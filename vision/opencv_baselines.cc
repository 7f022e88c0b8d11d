#include "vision/opencv_baselines.h"

#include <algorithm>

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "vision/nms.h"
#include "vision/params.h"

namespace mvrp {
namespace {

bool Inside(const cv::Point2f& p, int border, int cols, int rows) {
  return p.x >= border && p.y >= border && p.x < cols - border && p.y < rows - border;
}

}  // namespace

std::string Fast9CvOptions::Check() const { return CheckFields(*this); }

std::string HarrisCvOptions::Check() const { return CheckFields(*this); }

std::string ShiTomasiCvOptions::Check() const { return CheckFields(*this); }

Fast9CvDetector::Fast9CvDetector(const Fast9CvOptions& options, std::string name)
    : options_(options), name_(std::move(name)) {}

DetectorParams Fast9CvDetector::Params() const { return ToParams(options_); }

void Fast9CvDetector::Detect(const cv::Mat& v, std::vector<FeaturePoint>* out) {
  CV_Assert(v.type() == CV_8UC1);
  out->clear();
  keypoints_.clear();
  cv::FAST(v, keypoints_, options_.threshold, options_.nonmax, cv::FastFeatureDetector::TYPE_9_16);
  for (const cv::KeyPoint& kp : keypoints_)
    if (Inside(kp.pt, options_.border, v.cols, v.rows)) out->push_back({kp.pt, kp.response});
  KeepStrongest(options_.max_points, out);
}

HarrisCvDetector::HarrisCvDetector(const HarrisCvOptions& options, std::string name)
    : options_(options), name_(std::move(name)) {}

DetectorParams HarrisCvDetector::Params() const { return ToParams(options_); }

void HarrisCvDetector::Detect(const cv::Mat& v, std::vector<FeaturePoint>* out) {
  CV_Assert(v.type() == CV_8UC1);
  out->clear();
  cv::cornerHarris(v, response_, options_.block_size, options_.ksize, options_.k);
  double max_r = 0;
  cv::minMaxLoc(response_, nullptr, &max_r);
  const float threshold =
      static_cast<float>(std::max(options_.threshold_abs, options_.threshold_rel * max_r));
  candidates_.clear();
  const int b = options_.border;
  for (int y = b; y < v.rows - b; ++y) {
    const float* r = response_.ptr<float>(y);
    for (int x = b; x < v.cols - b; ++x)
      if (r[x] > threshold) candidates_.emplace_back(x, y);
  }
  SuppressNonMaxima(response_, candidates_, options_.nms_radius, out);
  KeepStrongest(options_.max_points, out);
}

ShiTomasiCvDetector::ShiTomasiCvDetector(const ShiTomasiCvOptions& options, std::string name)
    : options_(options), name_(std::move(name)) {}

DetectorParams ShiTomasiCvDetector::Params() const { return ToParams(options_); }

void ShiTomasiCvDetector::Detect(const cv::Mat& v, std::vector<FeaturePoint>* out) {
  CV_Assert(v.type() == CV_8UC1);
  out->clear();
  const int b = options_.border;
  if (v.rows <= 2 * b || v.cols <= 2 * b) return;
  if (mask_.size() != v.size()) {
    mask_ = cv::Mat::zeros(v.size(), CV_8UC1);
    mask_(cv::Rect(b, b, v.cols - 2 * b, v.rows - 2 * b)).setTo(255);
  }
  corners_.clear();
  quality_.clear();
  cv::goodFeaturesToTrack(v, corners_, options_.max_points, options_.quality, options_.min_distance,
                          mask_, quality_, options_.block_size, options_.gradient_size, false,
                          0.04);
  for (size_t i = 0; i < corners_.size(); ++i)
    if (quality_[i] > options_.min_response) out->push_back({corners_[i], quality_[i]});
  KeepStrongest(options_.max_points, out);
}

}  // namespace mvrp
