#include "vision/harris.h"

#include <algorithm>
#include <cmath>

#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

#include "vision/nms.h"
#include "vision/params.h"

namespace mvrp {

std::string HarrisOptions::Check() const { return CheckFields(*this); }

int HarrisWindowSize(double sigma) { return 2 * static_cast<int>(std::ceil(2.5 * sigma)) + 1; }

float HarrisResponse(const cv::Mat& v, double sigma, double k, cv::Mat* response,
                     HarrisBuffers* buffers) {
  CV_Assert(v.type() == CV_8UC1);
  const int rows = v.rows, cols = v.cols;
  response->create(rows, cols, CV_32FC1);
  if (rows == 0 || cols == 0) return 0;
  HarrisBuffers& buf = *buffers;
  cv::copyMakeBorder(v, buf.padded, 1, 1, 1, 1, cv::BORDER_REFLECT_101);
  for (cv::Mat* m : {&buf.uu, &buf.uv, &buf.vv, &buf.suu, &buf.suv, &buf.svv})
    m->create(rows, cols, CV_32FC1);

  // Sobel derivatives and their products in one pass over the padded image.
  const float s2 = 1.0f / 64;  // (1/8)² from the Sobel scale
  for (int y = 0; y < rows; ++y) {
    const uchar* a = buf.padded.ptr<uchar>(y);  // row y − 1 of v, shifted by the border
    const uchar* b = buf.padded.ptr<uchar>(y + 1);
    const uchar* c = buf.padded.ptr<uchar>(y + 2);
    float* uu = buf.uu.ptr<float>(y);
    float* uv = buf.uv.ptr<float>(y);
    float* vv = buf.vv.ptr<float>(y);
    for (int x = 0; x < cols; ++x) {
      const int gx = (a[x + 2] - a[x]) + 2 * (b[x + 2] - b[x]) + (c[x + 2] - c[x]);
      const int gy = (c[x] - a[x]) + 2 * (c[x + 1] - a[x + 1]) + (c[x + 2] - a[x + 2]);
      uu[x] = static_cast<float>(gx * gx) * s2;
      uv[x] = static_cast<float>(gx * gy) * s2;
      vv[x] = static_cast<float>(gy * gy) * s2;
    }
  }
  // The Gaussian window w(u,v), separable.
  const int ksize = HarrisWindowSize(sigma);
  const cv::Size window(ksize, ksize);
  cv::GaussianBlur(buf.uu, buf.suu, window, sigma, sigma, cv::BORDER_REFLECT_101);
  cv::GaussianBlur(buf.uv, buf.suv, window, sigma, sigma, cv::BORDER_REFLECT_101);
  cv::GaussianBlur(buf.vv, buf.svv, window, sigma, sigma, cv::BORDER_REFLECT_101);

  const float kf = static_cast<float>(k);
  float max_r = 0;
  for (int y = 0; y < rows; ++y) {
    const float* pa = buf.suu.ptr<float>(y);
    const float* pb = buf.suv.ptr<float>(y);
    const float* pc = buf.svv.ptr<float>(y);
    float* r = response->ptr<float>(y);
    int x = 0;
#if CV_SIMD128
    const cv::v_float32x4 vk = cv::v_setall_f32(kf);
    cv::v_float32x4 vmax = cv::v_setzero_f32();
    for (; x + 4 <= cols; x += 4) {
      const cv::v_float32x4 a = cv::v_load(pa + x), b = cv::v_load(pb + x), c = cv::v_load(pc + x);
      const cv::v_float32x4 tr = a + c;
      const cv::v_float32x4 rv = a * c - b * b - vk * tr * tr;
      cv::v_store(r + x, rv);
      vmax = cv::v_max(vmax, rv);
    }
    max_r = std::max(max_r, cv::v_reduce_max(vmax));
#endif
    for (; x < cols; ++x) {
      const float a = pa[x], b = pb[x], c = pc[x];
      const float tr = a + c;
      r[x] = a * c - b * b - kf * tr * tr;
      max_r = std::max(max_r, r[x]);
    }
  }
  return max_r;
}

HarrisDetector::HarrisDetector(const HarrisOptions& options, std::string name)
    : options_(options), name_(std::move(name)) {}

DetectorParams HarrisDetector::Params() const { return ToParams(options_); }

void HarrisDetector::Detect(const cv::Mat& v, std::vector<FeaturePoint>* out) {
  out->clear();
  const float max_r = HarrisResponse(v, options_.sigma, options_.k, &response_, &buffers_);
  const float threshold = static_cast<float>(
      std::max(options_.threshold_abs, options_.threshold_rel * static_cast<double>(max_r)));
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

}  // namespace mvrp
