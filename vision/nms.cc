#include "vision/nms.h"

#include <algorithm>

namespace mvrp {

void SuppressNonMaxima(const cv::Mat& response, const std::vector<cv::Point>& candidates,
                       int radius, std::vector<FeaturePoint>* out) {
  CV_Assert(response.type() == CV_32FC1);
  const int rows = response.rows, cols = response.cols;
  for (const cv::Point& p : candidates) {
    const float r = response.at<float>(p.y, p.x);
    const int y0 = std::max(0, p.y - radius), y1 = std::min(rows - 1, p.y + radius);
    const int x0 = std::max(0, p.x - radius), x1 = std::min(cols - 1, p.x + radius);
    bool keep = true;
    for (int y = y0; y <= y1 && keep; ++y) {
      const float* row = response.ptr<float>(y);
      for (int x = x0; x <= x1; ++x) {
        const bool before = y < p.y || (y == p.y && x < p.x);
        if (before ? row[x] >= r : row[x] > r) {
          keep = false;
          break;
        }
      }
    }
    if (keep) out->push_back({cv::Point2f(static_cast<float>(p.x), static_cast<float>(p.y)), r});
  }
}

void KeepStrongest(int max_points, std::vector<FeaturePoint>* points) {
  auto stronger = [](const FeaturePoint& a, const FeaturePoint& b) {
    if (a.response != b.response) return a.response > b.response;
    if (a.pt.y != b.pt.y) return a.pt.y < b.pt.y;
    return a.pt.x < b.pt.x;
  };
  const size_t keep = static_cast<size_t>(std::max(0, max_points));
  if (points->size() > keep) {
    std::nth_element(points->begin(), points->begin() + keep, points->end(), stronger);
    points->resize(keep);
  }
  std::sort(points->begin(), points->end(), stronger);
}

}  // namespace mvrp
