#include "vision/point_uncertainty.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "vision/detector.h"

namespace mvrp {

double ImageNoiseDn(const cv::Mat& v) {
  constexpr double kQuantisation = 0.28867513459481287;  // 1 / sqrt(12)
  if (v.type() != CV_8UC1 || v.rows < 3 || v.cols < 3) return kQuantisation;
  thread_local std::vector<int> responses;
  responses.clear();
  for (int y = 1; y + 1 < v.rows; y += 2) {
    const uint8_t* a = v.ptr<uint8_t>(y - 1);
    const uint8_t* b = v.ptr<uint8_t>(y);
    const uint8_t* c = v.ptr<uint8_t>(y + 1);
    for (int x = 1; x + 1 < v.cols; x += 2) {
      const uint8_t lo = std::min({a[x - 1], a[x], a[x + 1], b[x - 1], b[x], b[x + 1], c[x - 1],
                                   c[x], c[x + 1]});
      const uint8_t hi = std::max({a[x - 1], a[x], a[x + 1], b[x - 1], b[x], b[x + 1], c[x - 1],
                                   c[x], c[x + 1]});
      if (lo == 0 || hi == 255) continue;  // clipped: the noise is not all there
      const int r = a[x - 1] - 2 * a[x] + a[x + 1] - 2 * b[x - 1] + 4 * b[x] - 2 * b[x + 1] +
                    c[x - 1] - 2 * c[x] + c[x + 1];
      responses.push_back(std::abs(r));
    }
  }
  if (responses.size() < 16) return kQuantisation;
  const auto mid = responses.begin() + static_cast<std::ptrdiff_t>(responses.size() / 2);
  std::nth_element(responses.begin(), mid, responses.end());
  // The median of |response| of integers: interpolated within the median's unit step (a count of
  // the values below it), so that small noise does not read as 0 or 1 DN.
  const int m = *mid;
  const auto below = std::count_if(responses.begin(), responses.end(), [m](int r) { return r < m; });
  const auto at = std::count(responses.begin(), responses.end(), m);
  const double frac = (0.5 * static_cast<double>(responses.size()) - below) / std::max<long>(1, at);
  const double median = std::max(0.0, m - 0.5 + frac);
  return std::max(kQuantisation, 1.482602218505602 * median / 6.0);
}

LightMeasure MeasureLight(const cv::Mat& v, cv::Point2f pt) {
  constexpr int kR = 5;
  LightMeasure m;
  if (v.type() != CV_8UC1 || v.empty()) return m;
  const int cx = static_cast<int>(std::lround(pt.x)), cy = static_cast<int>(std::lround(pt.y));
  const auto at = [&](int x, int y) {
    return static_cast<int>(
        v.at<uint8_t>(std::clamp(y, 0, v.rows - 1), std::clamp(x, 0, v.cols - 1)));
  };
  int perimeter[8 * kR];
  int n = 0;
  for (int d = -kR; d < kR; ++d) {
    perimeter[n++] = at(cx + d, cy - kR);
    perimeter[n++] = at(cx + kR, cy + d);
    perimeter[n++] = at(cx - d, cy + kR);
    perimeter[n++] = at(cx - kR, cy - d);
  }
  std::nth_element(perimeter, perimeter + n / 2, perimeter + n);
  m.background = perimeter[n / 2];
  for (int y = -2; y <= 2; ++y)
    for (int x = -2; x <= 2; ++x) m.peak = std::max<double>(m.peak, at(cx + x, cy + y));
  m.contrast = std::max(0.0, m.peak - m.background);
  const double half = m.background + 0.5 * m.contrast;
  int above = 0;
  for (int y = -kR; y <= kR; ++y)
    for (int x = -kR; x <= kR; ++x) {
      const int value = at(cx + x, cy + y);
      above += m.contrast > 0 && value >= half;
      m.saturated += value >= 255;
    }
  m.radius_px = std::sqrt(above / 3.14159265358979323846);
  return m;
}

namespace {

struct ModelEntry {
  const char* name;
  ErrorModel model;
};

// From scripts/calibrate.py on scenes/campaigns/calibration.yaml (docs/results.md, "Uncertainty").
const ModelEntry kDefaultModels[] = {
    {"harris", {0.5, 0.3, 1.0, 1.0, 0.02}},
};

}  // namespace

ErrorModel DefaultErrorModel(const std::string& name) {
  for (std::string n = name;;) {
    for (const ModelEntry& e : kDefaultModels)
      if (n == e.name) return e.model;
    const size_t plus = n.rfind('+');
    if (plus == std::string::npos || plus == 0) return ErrorModel();
    n.resize(plus);
  }
}

void AssignCovariances(const cv::Mat& v, double noise_dn, const ErrorModel& model,
                       std::vector<FeaturePoint>* points) {
  const double fit_scale2 = model.fit_scale * model.fit_scale;
  const double fit_floor2 = model.fit_floor_px * model.fit_floor_px;
  for (FeaturePoint& p : *points) {
    const LightMeasure light = MeasureLight(v, p.pt);
    p.light_radius_px = static_cast<float>(light.radius_px);
    p.light_contrast = static_cast<float>(light.contrast);
    if (p.fit_uu > 0) {
      p.cov_uu = static_cast<float>(fit_scale2 * p.fit_uu + fit_floor2);
      p.cov_uv = static_cast<float>(fit_scale2 * p.fit_uv);
      p.cov_vv = static_cast<float>(fit_scale2 * p.fit_vv + fit_floor2);
      continue;
    }
    const double r = light.radius_px;
    const double noise = model.noise_gain * noise_dn * std::max(r, 1.0) / std::max(light.contrast, 1.0);
    const double s2 = model.floor_px * model.floor_px + (model.size_gain * r) * (model.size_gain * r) +
                      noise * noise;
    p.cov_uu = p.cov_vv = static_cast<float>(s2);
    p.cov_uv = 0;
  }
}

}  // namespace mvrp
