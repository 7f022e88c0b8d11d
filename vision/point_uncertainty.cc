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
      const uint8_t lo =
          std::min({a[x - 1], a[x], a[x + 1], b[x - 1], b[x], b[x + 1], c[x - 1], c[x], c[x + 1]});
      const uint8_t hi =
          std::max({a[x - 1], a[x], a[x + 1], b[x - 1], b[x], b[x + 1], c[x - 1], c[x], c[x + 1]});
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
  const auto below =
      std::count_if(responses.begin(), responses.end(), [m](int r) { return r < m; });
  const auto at = std::count(responses.begin(), responses.end(), m);
  const double frac = (0.5 * static_cast<double>(responses.size()) - below) / std::max<long>(1, at);
  const double median = std::max(0.0, m - 0.5 + frac);
  return std::max(kQuantisation, 1.482602218505602 * median / 6.0);
}

LightMeasure MeasureLight(const cv::Mat& v, cv::Point2f pt) {
  constexpr int kR = 8;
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

constexpr double kWeakSnr = 3, kWeakSigmaPx = 2;

struct ModelEntry {
  const char* name;
  ErrorModel model;
};

// From scripts/calibrate.py on scenes/campaigns/calibration.yaml (docs/results.md, "Uncertainty").
const ModelEntry kDefaultModels[] = {
    {"fast", {0.3399, 0.1349, 0, 1, 0.02}},
    {"fast+fit", {0, 0.3076, 1.091e-06, 1.563, 0.00378}},
    {"fast+subpix", {0.1222, 0.1195, 0.2016, 1, 0.02}},
    {"fast9-cv", {0.09246, 0.3311, 0, 1, 0.02}},
    {"fast9-cv+fit", {0, 0.2698, 0, 1.554, 0.00393}},
    {"fast9-cv+subpix", {0.1121, 0.2493, 0, 1, 0.02}},
    {"harris", {0.233, 0.1248, 0, 1, 0.02}},
    {"harris+fit", {1.854, 0, 0, 1.595, 0.003856}},
    {"harris+subpix", {0.1679, 0.1004, 0, 1, 0.02}},
    {"harris-cv", {0.3549, 0.0983, 0.2002, 1, 0.02}},
    {"harris-cv+fit", {1.625, 0, 1.277e-06, 1.595, 0.003811}},
    {"harris-cv+subpix", {0.2051, 0.1086, 0.2029, 1, 0.02}},
    {"shi-tomasi-cv", {0.2496, 0.09076, 0, 1, 0.02}},
    {"shi-tomasi-cv+fit", {0.9421, 0, 0, 1.548, 0.003848}},
    {"shi-tomasi-cv+subpix", {0.1666, 0.08862, 0, 1, 0.02}},
    {"susan", {0.9265, 0.2182, 0, 1, 0.02}},
    {"susan+fit", {2.766, 0, 0, 1.587, 0.003782}},
    {"susan+subpix", {0, 0.1915, 0, 1, 0.02}},
};

}  // namespace

ErrorModel DefaultErrorModel(const std::string& name) {
  const ModelEntry* e = FindByName(kDefaultModels, name);
  return e ? e->model : ErrorModel();
}

void AssignCovariances(const cv::Mat& v, double noise_dn, const ErrorModel& model,
                       std::vector<FeaturePoint>* points, double base_floor_px) {
  const double fit_scale2 = model.fit_scale * model.fit_scale;
  const double fit_floor2 = model.fit_floor_px * model.fit_floor_px;
  for (FeaturePoint& p : *points) {
    const LightMeasure light = MeasureLight(v, p.pt);
    p.light_radius_px = static_cast<float>(light.radius_px);
    p.light_contrast = static_cast<float>(light.contrast);
    // A point with less contrast than kWeakSnr times the noise is not a light the image shows:
    // located only to about its detector's window.
    const double weak2 = light.contrast < kWeakSnr * noise_dn ? kWeakSigmaPx * kWeakSigmaPx : 0;
    if (p.fit_uu > 0) {
      const double scale = (1 - p.fit_excess) + fit_scale2 * p.fit_excess;
      p.cov_uu = static_cast<float>(std::max(scale * p.fit_uu + fit_floor2, weak2));
      p.cov_uv = static_cast<float>(scale * p.fit_uv);
      p.cov_vv = static_cast<float>(std::max(scale * p.fit_vv + fit_floor2, weak2));
      continue;
    }
    const double r = light.radius_px;
    const double noise =
        model.noise_gain * noise_dn * std::max(r, 1.0) / std::max(light.contrast, 1.0);
    const double s2 = model.floor_px * model.floor_px +
                      (model.size_gain * r) * (model.size_gain * r) + noise * noise;
    p.cov_uu = p.cov_vv = static_cast<float>(std::max({s2, weak2, base_floor_px * base_floor_px}));
    p.cov_uv = 0;
  }
}

}  // namespace mvrp
