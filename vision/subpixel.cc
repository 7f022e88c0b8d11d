#include "vision/subpixel.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "vision/params.h"

namespace mvrp {

std::string SubpixelOptions::Check() const { return CheckFields(*this); }

namespace {

// Weighted centroid around (cx, cy) and the fraction of the weight on the window's perimeter;
// false when the window holds no weight.
bool Centroid(const cv::Mat& v, int cx, int cy, int radius, cv::Point2f* out,
              double* rim_fraction) {
  const int x0 = std::max(0, cx - radius), x1 = std::min(v.cols - 1, cx + radius);
  const int y0 = std::max(0, cy - radius), y1 = std::min(v.rows - 1, cy + radius);
  if (x0 >= x1 || y0 >= y1) return false;
  // Perimeter median as the local background (at most 4·30 pixels).
  std::array<uchar, 128> ring;
  size_t n = 0;
  for (int x = x0; x <= x1; ++x) {
    ring[n++] = v.at<uchar>(y0, x);
    ring[n++] = v.at<uchar>(y1, x);
  }
  for (int y = y0 + 1; y < y1; ++y) {
    ring[n++] = v.at<uchar>(y, x0);
    ring[n++] = v.at<uchar>(y, x1);
  }
  std::nth_element(ring.begin(), ring.begin() + n / 2, ring.begin() + n);
  const int background = ring[n / 2];
  double sw = 0, sx = 0, sy = 0, rim = 0;
  for (int y = y0; y <= y1; ++y) {
    const uchar* row = v.ptr<uchar>(y);
    for (int x = x0; x <= x1; ++x) {
      const int w = row[x] - background;
      if (w <= 0) continue;
      if (y == y0 || y == y1 || x == x0 || x == x1) rim += w;
      sw += w;
      sx += static_cast<double>(w) * x;
      sy += static_cast<double>(w) * y;
    }
  }
  if (sw <= 0) return false;
  *out = cv::Point2f(static_cast<float>(sx / sw), static_cast<float>(sy / sw));
  *rim_fraction = rim / sw;
  return true;
}

}  // namespace

void RefineSubpixel(const cv::Mat& v, const SubpixelOptions& options,
                    std::vector<FeaturePoint>* points) {
  CV_Assert(v.type() == CV_8UC1);
  for (FeaturePoint& fp : *points) {
    const cv::Point2f start = fp.pt;
    int cx = static_cast<int>(std::lround(start.x)), cy = static_cast<int>(std::lround(start.y));
    cv::Point2f p;
    double rim_fraction = 1;
    bool ok = false;
    for (int it = 0; it < options.iterations; ++it) {
      if (!Centroid(v, cx, cy, options.radius, &p, &rim_fraction)) break;
      ok = true;
      const int nx = static_cast<int>(std::lround(p.x)), ny = static_cast<int>(std::lround(p.y));
      if (nx == cx && ny == cy) break;
      cx = nx, cy = ny;
    }
    if (ok && rim_fraction <= options.max_rim_fraction &&
        std::hypot(p.x - start.x, p.y - start.y) <= options.max_shift)
      fp.pt = p;
  }
}

SubpixelDetector::SubpixelDetector(std::unique_ptr<Detector> base, const SubpixelOptions& options)
    : base_(std::move(base)), options_(options), name_(base_->name() + "+subpix") {}

void SubpixelDetector::Detect(const cv::Mat& v, std::vector<FeaturePoint>* out) {
  base_->Detect(v, out);
  Refine(v, out);
}

void SubpixelDetector::Refine(const cv::Mat& v, std::vector<FeaturePoint>* points) {
  RefineSubpixel(v, options_, points);
}

DetectorParams SubpixelDetector::Params() const {
  DetectorParams params = base_->Params();
  for (const auto& [key, value] : ToParams(options_, "subpix_")) params[key] = value;
  return params;
}

}  // namespace mvrp
