#include "render/auto_exposure.h"

#include <algorithm>
#include <cmath>

namespace mvrp {

double MeteredLevel(const cv::Mat& linear) {
  double sum = 0;
  for (int r = 0; r < linear.rows; ++r) {
    const float* p = linear.ptr<float>(r);
    double row = 0;
    for (int c = 0; c < linear.cols; ++c)
      row += 0.2126 * p[3 * c] + 0.7152 * p[3 * c + 1] + 0.0722 * p[3 * c + 2];
    sum += row;
  }
  const double n = static_cast<double>(linear.rows) * linear.cols;
  return n > 0 ? sum / n : 0.0;
}

double SettledExposureGain(const AutoExposureOptions& o, double exposure, double metered) {
  const double level = std::max(exposure * metered, 1e-9);
  return std::clamp(o.target / level, o.min_gain, o.max_gain);
}

int AutoExposureWindow(const AutoExposureOptions& o, double dt_s) {
  if (!(o.time_constant_s > 0) || !(dt_s > 0)) return 1;
  const double w = std::ceil(20.0 * o.time_constant_s / dt_s);
  return w >= kMaxAutoExposureWindow ? kMaxAutoExposureWindow : std::max(1, static_cast<int>(w));
}

double NextExposureGain(const AutoExposureOptions& o, double exposure, double gain, double metered,
                        double dt_s) {
  const double wanted = SettledExposureGain(o, exposure, metered);
  const double a = o.time_constant_s > 0 ? 1.0 - std::exp(-dt_s / o.time_constant_s) : 1.0;
  const double g = std::exp(std::log(gain) + a * (std::log(wanted) - std::log(gain)));
  return std::clamp(g, o.min_gain, o.max_gain);
}

}  // namespace mvrp
